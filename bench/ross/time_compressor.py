"""In-process times of ROSS's compressor_example() modal at 4000 rpm (12 modes) and its
50-speed Campbell over 0..12000 rpm, the cases `rotordyn modal/campbell` are compared with
in docs/benchmarks.md (issue 14). Prints one JSON line.

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /work/venv-ross/bin/python bench/ross/time_compressor.py
"""
import json
import sys
import time
import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import ross as rs


def fresh():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return rs.compressor_example()


def best(fn, repeat):
    out = []
    for _ in range(repeat):
        rotor = fresh()  # run_modal is memoised per instance
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            fn(rotor)
        out.append(time.perf_counter() - t0)
    return out


case = sys.argv[1] if len(sys.argv) > 1 else "both"
res = {}
if case in ("modal", "both"):
    res["modal_s"] = best(lambda r: r.run_modal(4000 * np.pi / 30, num_modes=24), 5)
if case in ("campbell", "both"):
    speeds = np.linspace(0.0, 12000 * np.pi / 30, 50)
    res["campbell_s"] = best(lambda r: r.run_campbell(speeds), 2)
print(json.dumps(res))
