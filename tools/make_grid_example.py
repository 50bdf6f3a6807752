"""Write the small lattice platform that ships in ssclib/data (ssclib.model.grid.example_grid).

Run from the top of the repository as ``PYTHONPATH=. python tools/make_grid_example.py``. It writes
``grid_example_M.mtx.gz``, ``grid_example_K.mtx.gz`` (symmetric Matrix Market, 17 digits, gzip
without a time stamp, so the bytes depend only on the model) and ``grid_example.json`` (DOF
labels, ports and the rest of the model's ``info``). tests/test_grid.py checks that the
shipped files are what this writes.
"""

from __future__ import annotations

import json
from pathlib import Path

from ssclib.model.grid import EXAMPLE_BAYS, space_grid

DATA = Path(__file__).resolve().parents[1] / "ssclib" / "data"


def main() -> None:
    s = space_grid(*EXAMPLE_BAYS)
    s.to_matrix_market(DATA / "grid_example_M.mtx.gz", DATA / "grid_example_K.mtx.gz")
    meta = {"made_by": f"ssclib.model.grid.space_grid{EXAMPLE_BAYS}", **s.info, "dof_labels": list(s.dof_labels)}
    (DATA / "grid_example.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"wrote {s.n}-DOF example to {DATA}")


if __name__ == "__main__":
    main()
