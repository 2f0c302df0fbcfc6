#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Export MobileSAM to a zopp-segmenter/1 TorchScript file (docs/vision.md, "Segmenter").

Written against ChaoningZhang/MobileSAM @ 34bbbfdface3c18e5221aa7de6032d7220c6c6a1
(mobile_sam/build_sam.py: build_sam_vit_t; modeling/sam.py, prompt_encoder.py,
mask_decoder.py). Any SAM-family model with SAM's image_encoder / prompt_encoder /
mask_decoder (SAM ViT-B/L/H from facebookresearch/segment-anything, which MobileSAM copies)
exports the same way with --model-type.

Run it where the upstream package and its checkpoint are:

  git clone https://github.com/ChaoningZhang/MobileSAM && cd MobileSAM
  git checkout 34bbbfdface3c18e5221aa7de6032d7220c6c6a1 && pip install -e .
  python3 ZOPP/tools/export/export_mobilesam.py --checkpoint weights/mobile_sam.pt --out mobile_sam.zopp.pt

The file holds both halves of the contract:
  encode(image [B,3,1024,1024] RGB in [0,1], zero padded)  -> {"embeddings": [B,256,64,64]}
  decode(embeddings [1,256,64,64], boxes [K,4] xyxy input px, mask_input [K,256,256] logits,
         has_mask [K]) -> {"masks": [K,256,256] logits, "scores": [K] predicted IoU}
SAM normalises with its pixel mean/std and pads *after* normalising; zopp pads with 0 before,
so the wrapper maps exact-zero pixels (the padding) to 0 after normalising as SAM does.
The script checks the traced file against the eager model (batch 1 and 3, 1 and 3 boxes).

Python packages: torch and the upstream source only. Upstream's tiny_vit_sam.py imports
DropPath, to_2tuple, trunc_normal_ and register_model from timm, and mobile_sam/__init__.py
imports its predictor, which needs torchvision; neither is used by the exported graph, so where
they are not installed the script stands in for the four timm names (DropPath is the identity at
inference, as timm's in eval mode) and imports mobile_sam.build_sam without the package's
__init__. --random-weights builds the real architecture with random weights instead of a
checkpoint: the export path checked without the weights (the output means nothing).

Checked so, against 34bbbfd with Debian's python3-torch 1.13 and neither timm nor torchvision:
  PYTHONPATH=MobileSAM python3 export_mobilesam.py --random-weights --out msam.pt
traces TinyViT and the decoder, matches the eager model at batch 1 and 3, writes a 48 MB file
that `zopp models check` accepts (input [1, 3, 1024, 1024], embeddings [256, 64, 64], masks
256x256) and that `zopp run --set vision.backend=torch` runs through every stage.
"""
import argparse
import importlib.util
import sys
import types
from collections.abc import Iterable

import torch
import torch.nn as nn


class Encoder(nn.Module):
    def __init__(self, sam):
        super().__init__()
        self.sam = sam
        self.register_buffer("mean", sam.pixel_mean.clone() / 255.0)
        self.register_buffer("std", sam.pixel_std.clone() / 255.0)

    def forward(self, image):
        x = (image - self.mean) / self.std
        padding = image.sum(dim=1, keepdim=True) == 0
        x = torch.where(padding, torch.zeros_like(x), x)
        return self.sam.image_encoder(x)


class Decoder(nn.Module):
    def __init__(self, sam):
        super().__init__()
        self.sam = sam

    def forward(self, embeddings, boxes, mask_input, has_mask):
        pe = self.sam.prompt_encoder
        sparse, dense_mask = pe(points=None, boxes=boxes, masks=mask_input.unsqueeze(1))
        no_mask = pe.no_mask_embed.weight.reshape(1, -1, 1, 1).expand_as(dense_mask)
        w = has_mask.view(-1, 1, 1, 1)
        dense = w * dense_mask + (1.0 - w) * no_mask
        low_res, iou = self.sam.mask_decoder(
            image_embeddings=embeddings,
            image_pe=pe.get_dense_pe(),
            sparse_prompt_embeddings=sparse,
            dense_prompt_embeddings=dense,
            multimask_output=False,
        )
        return low_res[:, 0], iou[:, 0]


class Segmenter(nn.Module):
    def __init__(self, encoder, decoder, input_size: int, mask_size: int):
        super().__init__()
        self.encoder = encoder
        self.decoder = decoder
        self.contract = "zopp-segmenter/1"
        self.input_size = input_size
        self.mask_size = mask_size

    @torch.jit.export
    def encode(self, image: torch.Tensor):
        # One image at a time: the encoder is traced at batch 1 (TinyViT's PatchMerging takes
        # its batch size from len(x), which a trace bakes in as a constant).
        embeddings = [self.encoder(image[i:i + 1]) for i in range(image.shape[0])]
        return {"embeddings": torch.cat(embeddings, dim=0)}

    @torch.jit.export
    def decode(self, embeddings: torch.Tensor, boxes: torch.Tensor, mask_input: torch.Tensor,
               has_mask: torch.Tensor):
        masks, scores = self.decoder(embeddings, boxes, mask_input, has_mask)
        return {"masks": masks, "scores": scores}


def _timm_stand_in():
    """The four timm names tiny_vit_sam.py imports, where timm is not installed."""
    if importlib.util.find_spec("timm") is not None:
        return

    class DropPath(nn.Module):  # stochastic depth: the identity at inference
        def __init__(self, drop_prob=0.0, scale_by_keep=True):
            super().__init__()
            self.drop_prob = drop_prob
            self.scale_by_keep = scale_by_keep

        def forward(self, x):
            return x

    def to_2tuple(x):
        return tuple(x) if isinstance(x, Iterable) and not isinstance(x, str) else (x, x)

    def trunc_normal_(tensor, mean=0.0, std=1.0, a=-2.0, b=2.0):
        return nn.init.trunc_normal_(tensor, mean, std, a, b)

    modules = {name: types.ModuleType(name)
               for name in ("timm", "timm.models", "timm.models.layers", "timm.models.registry")}
    modules["timm.models.layers"].DropPath = DropPath
    modules["timm.models.layers"].to_2tuple = to_2tuple
    modules["timm.models.layers"].trunc_normal_ = trunc_normal_
    modules["timm.models.registry"].register_model = lambda fn: fn
    sys.modules.update(modules)


def upstream_registry():
    """mobile_sam's sam_model_registry; without torchvision, imported past the package's
    __init__ (which pulls in the predictor and the automatic mask generator)."""
    _timm_stand_in()
    if importlib.util.find_spec("torchvision") is not None:
        from mobile_sam import sam_model_registry
        return sam_model_registry
    spec = importlib.util.find_spec("mobile_sam")
    if spec is None:
        sys.exit("error: the upstream package mobile_sam is not importable (pip install -e . in "
                 "a MobileSAM checkout, or PYTHONPATH=that checkout)")
    package = types.ModuleType("mobile_sam")
    package.__path__ = list(spec.submodule_search_locations)
    sys.modules["mobile_sam"] = package
    from mobile_sam.build_sam import sam_model_registry
    return sam_model_registry


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    weights = parser.add_mutually_exclusive_group(required=True)
    weights.add_argument("--checkpoint", help="the upstream checkpoint (weights/mobile_sam.pt)")
    weights.add_argument("--random-weights", action="store_true",
                         help="no checkpoint: the architecture with random weights (a check of "
                              "the export path only)")
    parser.add_argument("--model-type", default="vit_t", help="vit_t (MobileSAM), vit_b, vit_l, vit_h")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    torch.manual_seed(0)
    sam = upstream_registry()[args.model_type](checkpoint=args.checkpoint).eval()
    size = sam.image_encoder.img_size
    mask_size = 4 * sam.prompt_encoder.image_embedding_size[0]
    with torch.no_grad():
        # check_trace=False: torch 1.13's own re-trace check fails on TinyViT's view of a
        # transposed tensor ("view size is not compatible"); the eager comparison below checks
        # the traced file instead, at other batch sizes and box counts.
        image = torch.rand(1, 3, size, size)
        encoder = torch.jit.trace(Encoder(sam), image, check_trace=False)
        emb = encoder(image)
        k = 2
        example = (emb, torch.tensor([[100.0, 100.0, 400.0, 300.0]]).repeat(k, 1),
                   torch.zeros(k, mask_size, mask_size), torch.tensor([0.0, 1.0]))
        decoder = torch.jit.trace(Decoder(sam), example, check_trace=False)
        module = torch.jit.script(Segmenter(encoder, decoder, size, mask_size))
        # The traced file must agree with the eager model at other batch sizes and box counts.
        for b, kk in ((1, 1), (3, 3)):
            img = torch.rand(b, 3, size, size)
            e_ref = Encoder(sam)(img)
            e = module.encode(img)["embeddings"]
            assert torch.allclose(e, e_ref, atol=1e-4), "encoder differs from eager"
            boxes = torch.tensor([[50.0, 60.0, 500.0, 700.0]]).repeat(kk, 1)
            masks = torch.zeros(kk, mask_size, mask_size)
            has = torch.zeros(kk)
            ref, _ = Decoder(sam)(e[:1], boxes, masks, has)
            out = module.decode(e[:1], boxes, masks, has)["masks"]
            assert torch.allclose(out, ref, atol=1e-3), "decoder differs from eager"
    module.save(args.out)
    print(f"wrote {args.out}: zopp-segmenter/1, input {size}, masks {mask_size}; check it with "
          f"zopp models check {args.out}")


if __name__ == "__main__":
    main()
