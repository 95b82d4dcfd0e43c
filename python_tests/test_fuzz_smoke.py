"""Each fuzz harness builds and runs clean for a couple of seconds
(tools/fuzz.sh TARGET 2), so the harnesses keep building with the readers.
Long runs are tools/fuzz.sh's job; their results are in fuzz/README.md."""

import os
import shutil
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
TARGETS = subprocess.run(["bash", os.path.join(REPO, "tools", "fuzz.sh"), "list"], capture_output=True, text=True,
                         check=True).stdout.split()
SECONDS = "2"


def _clang_ready():
    cxx = shutil.which("clang++") or shutil.which("clang++-14")
    if not cxx:
        return "clang++ is not installed (bash tools/setup.sh clang libclang-rt-14-dev)"
    resources = subprocess.run([cxx, "-print-resource-dir"], capture_output=True, text=True).stdout.strip()
    if not os.path.exists(os.path.join(resources, "lib", "linux", "libclang_rt.fuzzer-x86_64.a")):
        return "libFuzzer is not installed (bash tools/setup.sh libclang-rt-14-dev)"
    return ""


@pytest.mark.parametrize("target", TARGETS)
def test_fuzz_harness_runs_clean(target):
    if target != "manifest":
        reason = _clang_ready()
        if reason:
            pytest.skip(reason)
    proc = subprocess.run(["bash", os.path.join(REPO, "tools", "fuzz.sh"), target, SECONDS], capture_output=True,
                          text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    last = proc.stdout.strip().splitlines()[-1]
    assert last.startswith("fuzz: %s:" % target) and last.endswith(", 0 findings"), last
