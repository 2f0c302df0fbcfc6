#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Export Grounding DINO (Swin-T OGC) with a fixed prompt list to a zopp-detector/1 TorchScript
file (docs/vision.md, "Detector").

Written against IDEA-Research/GroundingDINO @ 856dde20aee659246248e20734ef9ba5214f5e44
(groundingdino/util/inference.py: load_model, preprocess_caption, predict;
models/GroundingDINO/groundingdino.py: forward(samples, captions=...) -> pred_logits
[B, 900, 256] token logits, pred_boxes [B, 900, 4] normalised cx, cy, w, h).

The text side is baked in: the caption "p1 . p2 . ... ." is tokenised at export and traced as
constants, so zopp needs no tokenizer. Run it where the upstream package and weights are:

  git clone https://github.com/IDEA-Research/GroundingDINO && cd GroundingDINO
  git checkout 856dde20aee659246248e20734ef9ba5214f5e44 && pip install -e .
  python3 ZOPP/tools/export/export_groundingdino.py \\
      --config groundingdino/config/GroundingDINO_SwinT_OGC.py \\
      --checkpoint weights/groundingdino_swint_ogc.pth --size 800 \\
      --prompt car --prompt truck --prompt bus --prompt pedestrian --prompt "traffic cone" \\
      --out gdino_swint.zopp.pt

Contract: forward(image [B,3,S,S] RGB in [0,1], zero padded) -> {"boxes" [B,900,4] xyxy in
input pixels, "scores" [B,900] (the largest token probability, Grounding DINO's box score),
"labels" [B,900] int64 (the prompt whose tokens score highest), "label_scores" [B,900] (that
prompt's largest token probability, for the text threshold)}. zopp applies box_threshold,
text_threshold and per-prompt NMS (vision.detection). Differences from upstream's predict():
a square letterboxed input instead of "shorter side 800, longer at most 1333" (use --size to
trade speed for small objects), and the padding is part of the image (no NestedTensor mask).

Checked against the upstream source at 856dde2 with random weights of the real Swin-T OGC
architecture (Debian's python3-torch 1.13; no weights are reachable here):
  PYTHONPATH=GroundingDINO python3 tools/export/check_with_standins.py \
      tools/export/export_groundingdino.py --config .../GroundingDINO_SwinT_OGC.py \
      --random-weights --size 800 --prompt car --prompt truck --prompt pedestrian \
      --prompt "traffic cone" --out gdino.pt
traced, matched the eager model on two images, and wrote a 693 MB file that `zopp models
check` accepts. This machine has no Hugging Face transformers, so the text encoder there was
check_with_standins.py's BERT-base of the real sizes (12 layers, 768 wide) and a word-level
tokenizer with BERT's special-token ids, not upstream's; timm, torchvision, addict, yapf,
supervision, OpenCV, PIL, matplotlib and pycocotools were stood in for too. One fix came of it:
gradient checkpointing is turned off before the model is built (load_upstream).
"""
import argparse

import torch
import torch.nn as nn


class Core(nn.Module):
    def __init__(self, model, caption):
        super().__init__()
        self.model = model
        self.caption = caption

    def forward(self, image):
        out = self.model(image, captions=[self.caption])
        return out["pred_logits"], out["pred_boxes"]


class Detector(nn.Module):
    def __init__(self, core, positive_map, size: int, prompts):
        super().__init__()
        self.core = core
        self.register_buffer("positive_map", positive_map)  # [P, 256], 1 at a prompt's tokens
        self.register_buffer("mean", torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1))
        self.register_buffer("std", torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1))
        self.contract = "zopp-detector/1"
        self.input_size = size
        self.prompts = prompts

    def forward(self, image: torch.Tensor):
        x = (image - self.mean) / self.std
        x = torch.where(image.sum(dim=1, keepdim=True) == 0, torch.zeros_like(x), x)
        boxes, scores, labels, label_scores = [], [], [], []
        for i in range(image.shape[0]):  # traced at batch 1: the caption is baked for one image
            logits, cxcywh = self.core(x[i:i + 1])
            prob = logits.sigmoid()[0]                                  # [900, 256]
            per_prompt = (prob.unsqueeze(1) * self.positive_map.unsqueeze(0)).amax(dim=2)
            best, label = per_prompt.max(dim=1)
            c = cxcywh[0] * float(self.input_size)
            boxes.append(torch.stack([c[:, 0] - c[:, 2] / 2, c[:, 1] - c[:, 3] / 2,
                                      c[:, 0] + c[:, 2] / 2, c[:, 1] + c[:, 3] / 2], dim=1))
            scores.append(prob.max(dim=1).values)
            labels.append(label)
            label_scores.append(best)
        return {"boxes": torch.stack(boxes), "scores": torch.stack(scores),
                "labels": torch.stack(labels), "label_scores": torch.stack(label_scores)}


def positive_map(tokenizer, caption, prompts):
    """Per prompt, the tokens whose characters lie inside the prompt's span of the caption."""
    encoded = tokenizer(caption, return_offsets_mapping=True)
    result = torch.zeros(len(prompts), 256)
    start = 0
    for p, prompt in enumerate(prompts):
        begin = caption.index(prompt, start)
        end = begin + len(prompt)
        start = end
        for t, (a, b) in enumerate(encoded["offset_mapping"]):
            if b > a and a >= begin and b <= end and t < 256:
                result[p, t] = 1.0
        assert result[p].sum() > 0, f"prompt {prompt!r} has no tokens"
    return result


def load_upstream(config, checkpoint):
    """upstream's util.inference.load_model on the CPU, without that module's imports
    (supervision, OpenCV, PIL: only its image helpers need them), with gradient checkpointing
    off: the OGC config turns it on (use_checkpoint, use_transformer_ckpt), and a trace records
    torch.utils.checkpoint as a Python autograd function, which a TorchScript file cannot hold.
    Checkpointing changes no weight and no result, only what training keeps in memory."""
    from groundingdino.models import build_model
    from groundingdino.util.misc import clean_state_dict
    from groundingdino.util.slconfig import SLConfig

    args = SLConfig.fromfile(config)
    args.device = "cpu"
    args.use_checkpoint = False
    args.use_transformer_ckpt = False
    model = build_model(args)
    if checkpoint:
        state = torch.load(checkpoint, map_location="cpu")
        model.load_state_dict(clean_state_dict(state["model"]), strict=False)
    return model.eval()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    weights = parser.add_mutually_exclusive_group(required=True)
    weights.add_argument("--checkpoint", help="the upstream checkpoint (groundingdino_swint_ogc.pth)")
    weights.add_argument("--random-weights", action="store_true",
                         help="no checkpoint: the architecture with random weights (a check of "
                              "the export path only)")
    parser.add_argument("--prompt", action="append", required=True, help="repeat per prompt")
    parser.add_argument("--size", type=int, default=800)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    torch.manual_seed(0)
    model = load_upstream(args.config, args.checkpoint)
    prompts = [p.lower().strip() for p in args.prompt]
    caption = " . ".join(prompts)  # then upstream's preprocess_caption: a final "."
    caption = caption if caption.endswith(".") else caption + "."
    pmap = positive_map(model.tokenizer, caption, prompts)
    with torch.no_grad():
        example = torch.rand(1, 3, args.size, args.size)
        core = torch.jit.trace(Core(model, caption), example, check_trace=False)
        module = torch.jit.script(Detector(core, pmap, args.size, prompts))
        eager = Detector(Core(model, caption), pmap, args.size, prompts)
        img = torch.rand(2, 3, args.size, args.size)
        ref = eager(img)
        out = module(img)
        for key in ("boxes", "scores", "label_scores"):
            assert torch.allclose(out[key], ref[key], atol=1e-3), f"{key} differs from eager"
    module.save(args.out)
    print(f"wrote {args.out}: zopp-detector/1, input {args.size}, prompts {prompts}; check it "
          f"with zopp models check {args.out}")


if __name__ == "__main__":
    main()
