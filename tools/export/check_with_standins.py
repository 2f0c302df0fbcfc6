#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Run an export script of tools/export/ against the upstream model source where the upstream
project's Python dependencies are not installed, as on zopp's machines (Debian's python3-torch
only): a check of the export path with --random-weights, never a real export.

  PYTHONPATH=UPSTREAM_CHECKOUT python3 tools/export/check_with_standins.py \
      tools/export/export_groundingdino.py --config ... --random-weights ... --out gdino.pt

What it stands in for, each only where the package is missing:
  - transformers: a BERT-base of the real sizes (12 layers, 768 wide, 12 heads, random weights)
    with the attributes GroundingDINO's BertModelWarper reads (config, embeddings, encoder,
    pooler, get_extended_attention_mask, get_head_mask), and a word-level tokenizer with
    offsets and BERT's ids for [CLS] [SEP] . ? (upstream's is WordPiece, fetched from the hub);
  - timm: DropPath (the identity at inference), to_2tuple, trunc_normal_, register_model;
  - torchvision: its version, _is_tracing and box_area (what the model code calls);
  - addict: Dict (upstream's config loader's base);
  - supervision, cv2, PIL, pycocotools, matplotlib, yapf: imported by upstream modules for
    drawing, image files and config printing, never called on the export path: empty stubs.
So the exported file has the real image side and fusion, and a stand-in text encoder.
"""
import importlib.abc
import importlib.machinery
import importlib.util
import re
import runpy
import sys
import types
import zlib
from collections.abc import Iterable

import torch
import torch.nn as nn

class _Anything:
    def __init__(self, *a, **k): pass
    def __call__(self, *a, **k): return _Anything()
    def __getattr__(self, name): return _Anything()
    def __mro_entries__(self, bases): return (object,)

class _StubModule(types.ModuleType):
    def __getattr__(self, name):
        if name.startswith("__"): raise AttributeError(name)
        return _Anything
STUBS = tuple(n for n in ("supervision", "cv2", "PIL", "pycocotools", "matplotlib", "yapf")
              if importlib.util.find_spec(n) is None)
class _Finder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    def find_spec(self, name, path, target=None):
        if name.split(".")[0] in STUBS:
            return importlib.machinery.ModuleSpec(name, self, is_package=True)
        return None
    def create_module(self, spec):
        m = _StubModule(spec.name); m.__path__ = []; return m
    def exec_module(self, module): pass
sys.meta_path.insert(0, _Finder())

# addict.Dict: a dict with attribute access (SLConfig's base)
addict = types.ModuleType("addict")
class Dict(dict):
    def __getattr__(self, k):
        try: return self[k]
        except KeyError: raise AttributeError(k)
    def __setattr__(self, k, v): self[k] = v
    def __missing__(self, k): raise KeyError(k)
addict.Dict = Dict
if importlib.util.find_spec("addict") is None:
    sys.modules["addict"] = addict

# timm: four names
def _timm():
    class DropPath(nn.Module):
        def __init__(self, drop_prob=0.0, scale_by_keep=True):
            super().__init__(); self.drop_prob = drop_prob
        def forward(self, x): return x
    def to_2tuple(x): return tuple(x) if isinstance(x, Iterable) and not isinstance(x, str) else (x, x)
    def trunc_normal_(t, mean=0.0, std=1.0, a=-2.0, b=2.0): return nn.init.trunc_normal_(t, mean, std, a, b)
    for n in ("timm", "timm.models", "timm.models.layers", "timm.models.registry"):
        sys.modules[n] = types.ModuleType(n)
    L = sys.modules["timm.models.layers"]; L.DropPath = DropPath; L.to_2tuple = to_2tuple; L.trunc_normal_ = trunc_normal_
    sys.modules["timm.models.registry"].register_model = lambda f: f
if importlib.util.find_spec("timm") is None:
    _timm()

# torchvision: what groundingdino's model code calls
tv = types.ModuleType("torchvision"); tv.__version__ = "0.14.1"
tv._is_tracing = lambda: torch._C._get_tracing_state() is not None
_tv_modules = {n: _StubModule("torchvision." + n) for n in
               ("ops", "ops.boxes", "ops.misc", "models", "models._utils", "transforms",
                "transforms.functional")}
def _box_area(b): return (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
_tv_modules["ops.boxes"].box_area = _box_area
_tv_modules["ops"].box_area = _box_area
tv.ops = _tv_modules["ops"]; tv.models = _tv_modules["models"]; tv.transforms = _tv_modules["transforms"]
if importlib.util.find_spec("torchvision") is None:
    sys.modules["torchvision"] = tv
    sys.modules.update({"torchvision." + n: m for n, m in _tv_modules.items()})

# transformers: a BERT-base of the real sizes (random weights) and a word-level tokenizer with
# offsets and BERT's special-token ids.
tf = types.ModuleType("transformers"); mo = types.ModuleType("transformers.modeling_outputs")
class Output(dict):
    def __getattr__(self, k): return self.get(k)
    def __getitem__(self, k): return list(self.values())[k] if isinstance(k, int) else dict.__getitem__(self, k)
mo.BaseModelOutputWithPoolingAndCrossAttentions = lambda **kw: Output(**kw)
class BertConfig:
    hidden_size = 768; num_hidden_layers = 12; num_attention_heads = 12; intermediate_size = 3072
    max_position_embeddings = 512; type_vocab_size = 2; vocab_size = 30522; layer_norm_eps = 1e-12
    output_attentions = False; output_hidden_states = False; use_return_dict = True
    is_decoder = False; add_cross_attention = False; use_cache = False
class _Embeddings(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.word_embeddings = nn.Embedding(c.vocab_size, c.hidden_size)
        self.position_embeddings = nn.Embedding(c.max_position_embeddings, c.hidden_size)
        self.token_type_embeddings = nn.Embedding(c.type_vocab_size, c.hidden_size)
        self.LayerNorm = nn.LayerNorm(c.hidden_size, eps=c.layer_norm_eps)
    def forward(self, input_ids=None, position_ids=None, token_type_ids=None, inputs_embeds=None, past_key_values_length=0):
        n = input_ids.shape[1]
        if position_ids is None: position_ids = torch.arange(n).unsqueeze(0)
        if token_type_ids is None: token_type_ids = torch.zeros_like(input_ids)
        x = self.word_embeddings(input_ids) + self.position_embeddings(position_ids.long()) + self.token_type_embeddings(token_type_ids)
        return self.LayerNorm(x)
class _Layer(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.attn = nn.MultiheadAttention(c.hidden_size, c.num_attention_heads, batch_first=True)
        self.ln1 = nn.LayerNorm(c.hidden_size, eps=c.layer_norm_eps); self.ln2 = nn.LayerNorm(c.hidden_size, eps=c.layer_norm_eps)
        self.ff = nn.Sequential(nn.Linear(c.hidden_size, c.intermediate_size), nn.GELU(), nn.Linear(c.intermediate_size, c.hidden_size))
        self.heads = c.num_attention_heads
    def forward(self, x, ext_mask):
        # ext_mask: [B, 1, N, N] or [B, 1, 1, N], 0 where attended, -10000 where not
        b, n, _ = x.shape
        m = ext_mask.expand(b, 1, n, n).repeat_interleave(self.heads, dim=0).reshape(b * self.heads, n, n)
        a, _ = self.attn(x, x, x, attn_mask=m, need_weights=False)
        x = self.ln1(x + a)
        return self.ln2(x + self.ff(x))
class _Encoder(nn.Module):
    def __init__(self, c):
        super().__init__(); self.layer = nn.ModuleList([_Layer(c) for _ in range(c.num_hidden_layers)])
    def forward(self, h, attention_mask=None, **kw):
        for layer in self.layer: h = layer(h, attention_mask)
        return Output(last_hidden_state=h, past_key_values=None, hidden_states=None, attentions=None, cross_attentions=None)
class _Pooler(nn.Module):
    def __init__(self, c):
        super().__init__(); self.dense = nn.Linear(c.hidden_size, c.hidden_size)
    def forward(self, h): return torch.tanh(self.dense(h[:, 0]))
class BertModel(nn.Module):
    def __init__(self, c=None):
        super().__init__(); c = c or BertConfig(); self.config = c
        self.embeddings = _Embeddings(c); self.encoder = _Encoder(c); self.pooler = _Pooler(c)
    @classmethod
    def from_pretrained(cls, name): return cls(BertConfig())
    def get_extended_attention_mask(self, mask, shape, device=None):
        ext = mask[:, None, :, :] if mask.dim() == 3 else mask[:, None, None, :]
        return (1.0 - ext.float()) * -10000.0
    def invert_attention_mask(self, m): return self.get_extended_attention_mask(m, None)
    def get_head_mask(self, head_mask, n): return [None] * n
SPECIAL = {"[CLS]": 101, "[SEP]": 102, ".": 1012, "?": 1029, "[PAD]": 0}
class _Batch(dict):
    def __getattr__(self, k): return self[k]
    def to(self, device): return self
class Tokenizer:
    def convert_tokens_to_ids(self, tokens): return [SPECIAL.get(t, 1000 + zlib.crc32(t.encode()) % 29000) for t in tokens]
    def __call__(self, text, padding=None, return_tensors=None, return_offsets_mapping=False):
        texts = [text] if isinstance(text, str) else list(text)
        rows = []
        for t in texts:
            spans = [(m.start(), m.end()) for m in re.finditer(r"\w+|[^\w\s]", t)]
            ids = [101] + self.convert_tokens_to_ids([t[a:b] for a, b in spans]) + [102]
            rows.append((ids, [(0, 0)] + spans + [(0, 0)]))
        if return_tensors != "pt":
            ids, offs = rows[0]
            return _Batch(input_ids=ids, attention_mask=[1] * len(ids), token_type_ids=[0] * len(ids), offset_mapping=offs)
        n = max(len(r[0]) for r in rows)
        ids = torch.tensor([r[0] + [0] * (n - len(r[0])) for r in rows])
        am = torch.tensor([[1] * len(r[0]) + [0] * (n - len(r[0])) for r in rows])
        return _Batch(input_ids=ids, attention_mask=am, token_type_ids=torch.zeros_like(ids))
class AutoTokenizer:
    @staticmethod
    def from_pretrained(name): return Tokenizer()
tf.BertConfig = BertConfig; tf.BertModel = BertModel; tf.BertPreTrainedModel = nn.Module
tf.AutoTokenizer = AutoTokenizer; tf.BertTokenizer = AutoTokenizer; tf.RobertaModel = BertModel
tf.RobertaTokenizerFast = AutoTokenizer; tf.modeling_outputs = mo
if importlib.util.find_spec("transformers") is None:
    sys.modules["transformers"] = tf; sys.modules["transformers.modeling_outputs"] = mo

if __name__ == "__main__":
    if len(sys.argv) < 2 or "--random-weights" not in sys.argv:
        sys.exit("usage: check_with_standins.py EXPORT_SCRIPT ARGS... --random-weights "
                 "(stand-ins make a check of the export path, never a real export)")
    script = sys.argv[1]
    sys.argv = sys.argv[1:]
    runpy.run_path(script, run_name="__main__")
