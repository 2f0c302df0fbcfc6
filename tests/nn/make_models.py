#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Stand-in models for zopp's tests: the real contracts' names, ranks and dtypes
(docs/vision.md), tiny sizes, written as plain torch ops (nothing trained, nothing downloaded).

  make_models.py OUTDIR [--size S] [--mask-size M]

writes OUTDIR/detector.pt and OUTDIR/segmenter.pt, the known-answer stand-ins:
  - the detector boxes the connected regions of saturated colour (chroma = max - min of RGB
    above 0.25), 8-connected, found by iterated 3x3 max-pooling of pixel labels;
  - the segmenter's encoder is the image average-pooled to the mask grid (plus its chroma), its
    decoder keeps the cells inside the box whose colour differs from the ring just outside the box,
    and adds the previous mask (when given) as a weak prior;
and one module per contract violation the tests expect zopp to name (bad_*.pt).
"""
import argparse
import os
from typing import Dict, List

import torch
import torch.nn.functional as F


class SaturationDetector(torch.nn.Module):
    def __init__(self, size: int, prompts: List[str], max_detections: int = 32):
        super().__init__()
        self.contract = "zopp-detector/1"
        self.input_size = size
        self.prompts = prompts
        self.max_detections = max_detections
        self.min_chroma = 0.25
        self.min_area = 2

    def components(self, mask: torch.Tensor) -> torch.Tensor:
        s = mask.shape[-1]
        index = torch.arange(1, s * s + 1, dtype=torch.float32).view(1, s, s)
        labels = torch.where(mask, index.expand(mask.shape[0], s, s), torch.zeros_like(index))
        for _ in range(4 * s):
            grown = F.max_pool2d(labels.unsqueeze(1), 3, 1, 1).squeeze(1)
            grown = torch.where(mask, grown, torch.zeros_like(grown))
            if torch.equal(grown, labels):
                break
            labels = grown
        return labels

    def forward(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        return self.detect(image)

    def detect(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        b = image.shape[0]
        chroma = image.max(dim=1).values - image.min(dim=1).values
        # Components on a half-resolution grid (4x fewer cells, half the propagation steps).
        coarse = F.max_pool2d((chroma > self.min_chroma).float().unsqueeze(1), 2).squeeze(1) > 0.5
        labels = self.components(coarse)
        n = self.max_detections
        boxes = torch.zeros(b, n, 4)
        scores = torch.zeros(b, n)
        prompt = torch.full((b, n), -1, dtype=torch.int64)
        for i in range(b):
            values, counts = torch.unique(labels[i], return_counts=True)
            keep = (values > 0) & (counts >= self.min_area)
            values = values[keep]
            counts = counts[keep]
            order = torch.argsort(counts, descending=True)[:n]
            for k in range(int(order.numel())):
                where = torch.nonzero(labels[i] == values[order[k]])
                ys, xs = where[:, 0], where[:, 1]
                boxes[i, k] = 2.0 * torch.stack([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]).float()
                scores[i, k] = 0.5 + 0.5 * min(1.0, float(ys.numel()) / 64.0)
                prompt[i, k] = 0
        return {"boxes": boxes, "scores": scores, "labels": prompt}


class BorderSegmenter(torch.nn.Module):
    def __init__(self, size: int, mask_size: int):
        super().__init__()
        self.contract = "zopp-segmenter/1"
        self.input_size = size
        self.mask_size = mask_size
        self.tolerance = 0.12

    @torch.jit.export
    def encode(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        pooled = F.adaptive_avg_pool2d(image, [self.mask_size, self.mask_size])
        chroma = pooled.max(dim=1, keepdim=True).values - pooled.min(dim=1, keepdim=True).values
        return {"embeddings": torch.cat([pooled, chroma], dim=1)}

    def in_box(self, centres: torch.Tensor, box: torch.Tensor, grow: float) -> torch.Tensor:
        inx = (centres >= box[0] - grow) & (centres < box[2] + grow)
        iny = (centres >= box[1] - grow) & (centres < box[3] + grow)
        return iny.view(-1, 1) & inx.view(1, -1)

    @torch.jit.export
    def decode(self, embeddings: torch.Tensor, boxes: torch.Tensor, mask_input: torch.Tensor,
               has_mask: torch.Tensor) -> Dict[str, torch.Tensor]:
        m = self.mask_size
        colour = embeddings[0, :3]
        centres = torch.arange(m, dtype=torch.float32) + 0.5  # grid cell centres
        grid = boxes * (m / float(self.input_size))
        masks = torch.full((boxes.shape[0], m, m), -10.0)
        scores = torch.zeros(boxes.shape[0])
        for k in range(boxes.shape[0]):
            inside = self.in_box(centres, grid[k], 0.0)
            # The border: a two-cell ring just outside the box (the box may be tight).
            outer = self.in_box(centres, grid[k], 2.0) & ~inside
            if int(inside.sum()) == 0 or int(outer.sum()) == 0:
                continue
            border = colour[:, outer].median(dim=1).values
            distance = (colour - border.view(3, 1, 1)).abs().sum(dim=0)
            logits = (distance - self.tolerance) * 40.0
            if float(has_mask[k]) > 0.5:
                logits = logits + 0.25 * mask_input[k].clamp(-4.0, 4.0)
            masks[k] = torch.where(inside, logits, torch.full_like(logits, -10.0))
            scores[k] = (masks[k] > 0).float().mean()
        return {"masks": masks, "scores": scores}


# Contract violations, one per module: what zopp must name.
class BadRank(SaturationDetector):
    def forward(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        out = self.detect(image)
        out["boxes"] = out["boxes"].reshape(-1, 4)
        return out


class BadMissing(SaturationDetector):
    def forward(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        out = self.detect(image)
        return {"boxes": out["boxes"], "scores": out["scores"]}


class BadDtype(SaturationDetector):
    def forward(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        out = self.detect(image)
        out["labels"] = out["labels"].float()
        return out


class BadCuda(SaturationDetector):
    def forward(self, image: torch.Tensor) -> Dict[str, torch.Tensor]:
        out = self.detect(image)
        out["boxes"] = out["boxes"].to(torch.device("cuda"))
        return out


class BadTuple(torch.nn.Module):
    def __init__(self, size: int):
        super().__init__()
        self.contract = "zopp-detector/1"
        self.input_size = size
        self.prompts = ["car"]

    def forward(self, image: torch.Tensor):
        b = image.shape[0]
        return torch.zeros(b, 1, 4), torch.zeros(b, 1)


class BadMaskSize(BorderSegmenter):
    @torch.jit.export
    def decode(self, embeddings: torch.Tensor, boxes: torch.Tensor, mask_input: torch.Tensor,
               has_mask: torch.Tensor) -> Dict[str, torch.Tensor]:
        k = boxes.shape[0]
        return {"masks": torch.zeros(k, self.mask_size // 2, self.mask_size // 2),
                "scores": torch.zeros(k)}


def save(module: torch.nn.Module, path: str) -> None:
    torch.jit.script(module).save(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("outdir")
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--mask-size", type=int, default=64)
    parser.add_argument("--prompt", action="append", default=None)
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    torch.manual_seed(0)
    prompts = args.prompt or ["car"]
    out = lambda name: os.path.join(args.outdir, name)
    save(SaturationDetector(args.size, prompts), out("detector.pt"))
    save(BorderSegmenter(args.size, args.mask_size), out("segmenter.pt"))
    save(BadRank(args.size, prompts), out("bad_rank.pt"))
    save(BadMissing(args.size, prompts), out("bad_missing.pt"))
    save(BadDtype(args.size, prompts), out("bad_dtype.pt"))
    save(BadCuda(args.size, prompts), out("bad_cuda.pt"))
    save(BadTuple(args.size), out("bad_tuple.pt"))
    save(BadMaskSize(args.size, args.mask_size), out("bad_mask_size.pt"))
    with open(out("not_a_model.pt"), "w") as f:
        f.write("this is not a TorchScript archive\n")


if __name__ == "__main__":
    main()
