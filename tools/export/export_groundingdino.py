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

Not yet run against the upstream code: zopp's machines have no Hugging Face transformers (the
BERT text encoder's classes, and the bert-base-uncased tokenizer that upstream's from_pretrained
fetches from the hub when the model is built), nor timm, addict, yapf, supervision or
pycocotools, which groundingdino.py and util/inference.py import. What it calls was checked by
reading 856dde2: load_model(config, checkpoint, device), preprocess_caption, model.tokenizer
(a fast tokenizer: offsets), forward(samples, captions=[...]) taking a plain [B,3,H,W] tensor
(wrapped by upstream's tracing-safe nested_tensor_from_tensor_list), pred_logits [B, 900, 256]
(tokens past the caption at -inf) and pred_boxes normalised cx, cy, w, h; on a CPU the
deformable attention takes its pure-torch path (multi_scale_deformable_attn_pytorch).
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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--prompt", action="append", required=True, help="repeat per prompt")
    parser.add_argument("--size", type=int, default=800)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    from groundingdino.util.inference import load_model, preprocess_caption  # upstream

    model = load_model(args.config, args.checkpoint, device="cpu").eval()
    prompts = [p.lower().strip() for p in args.prompt]
    caption = preprocess_caption(" . ".join(prompts))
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
