"""Training precision chosen from what this processor can run.

bf16 autocast is only worth it (and, for oneDNN's LSTM, only works) where oneDNN has bf16
kernels: AVX-512 (BW/VL/DQ) or AMX on x86, bf16 on Arm. On an AVX2-only CPU the LSTM
forward fails to create a primitive, so ``auto`` must never pick bf16 there.
``INSTRUCT2ACT_NO_BF16=1`` makes this machine behave like one without bf16 (CI checks
the fp32 path on every processor with it).
"""
from __future__ import annotations

import functools
import os

from instruct2act.parser.errors import PrecisionError

CHOICES = ("auto", "bf16", "fp32")
ENV_OFF = "INSTRUCT2ACT_NO_BF16"


@functools.lru_cache(maxsize=None)
def _probe() -> tuple[bool, str]:
    import torch

    if not torch.backends.mkldnn.is_available():
        return False, "PyTorch was built without oneDNN"
    try:
        flag = bool(torch.ops.mkldnn._is_mkldnn_bf16_supported())
    except (AttributeError, RuntimeError):
        flag = False
    if not flag:
        return False, "oneDNN reports no bf16 kernels on this processor"
    # the flag is necessary, not sufficient: run the one layer that has failed in the wild
    try:
        lstm = torch.nn.LSTM(8, 8, batch_first=True, bidirectional=True)
        with torch.autocast("cpu", dtype=torch.bfloat16):
            out, _ = lstm(torch.randn(2, 3, 8, requires_grad=True))
        out.float().sum().backward()
    except RuntimeError as e:
        return False, f"a bf16 LSTM fails here ({str(e).splitlines()[0][:80]})"
    return True, "oneDNN bf16 kernels"


def bf16_supported() -> tuple[bool, str]:
    """(supported, why) for bf16 autocast training on this CPU."""
    if os.environ.get(ENV_OFF, "").strip() not in ("", "0"):
        return False, f"{ENV_OFF} is set"
    return _probe()


def resolve(choice: str) -> str:
    """``auto`` / ``bf16`` / ``fp32`` -> the precision to train with (``bf16`` or ``fp32``).

    An explicit ``bf16`` the processor cannot run is a one-line error rather than a
    crash deep inside the first batch."""
    if choice not in CHOICES:
        raise PrecisionError(f"--precision {choice!r}: valid are {', '.join(CHOICES)}")
    if choice == "fp32":
        return "fp32"
    ok, why = bf16_supported()
    if choice == "bf16" and not ok:
        raise PrecisionError(f"--precision bf16: not available on this processor ({why}); "
                             "use --precision auto or fp32")
    return "bf16" if ok else "fp32"
