"""graspscore: which grasps of a parallel gripper hold an object when lifted or slid, checked in MuJoCo.

The C++ core (``graspscore._graspscore``) does the work; this package finds the built-in data
(the gripper spec and MJCF, the built-in objects) and re-exports the API:

    import numpy as np
    import graspscore as gs

    hammer = gs.load_object("hammer")
    proposal = gs.propose(hammer, count=40)
    analysis = gs.analyze(hammer, proposal["poses"], widths=proposal["widths"])
    records = gs.validate(hammer, proposal["poses"], widths=proposal["widths"], threads=2)

Errors in the input raise :class:`InputError` (a :class:`ValueError`) naming the file, the
field and the value.
"""

import os as _os


def _find_data_dir():
    """The folder holding mjcf/fetch_gripper.json: beside the package (a wheel), the build
    tree's <build>/share/graspscore, or the install prefix's share/graspscore."""
    here = _os.path.dirname(_os.path.abspath(__file__))
    candidates = [_os.path.join(here, "data")]
    up = here
    for _ in range(5):
        up = _os.path.dirname(up)
        candidates.append(_os.path.join(up, "share", "graspscore"))
    for c in candidates:
        if _os.path.isfile(_os.path.join(c, "mjcf", "fetch_gripper.json")):
            return c
    return None


from ._graspscore import (  # noqa: E402
    Analysis,
    Gripper,
    InputError,
    Object,
    analyze,
    builtin_objects,
    calibrate,
    data_dir,
    load_gripper,
    load_object,
    probe,
    propose,
    read_analysis,
    report,
    set_data_dir,
    validate,
)

if not _os.environ.get("GRASPSCORE_DATA_DIR"):
    _data = _find_data_dir()
    if _data is not None:
        set_data_dir(_data)

__all__ = [
    "Analysis", "Gripper", "InputError", "Object", "analyze", "builtin_objects", "calibrate", "data_dir",
    "load_gripper", "load_object", "probe", "propose", "read_analysis", "report", "set_data_dir", "validate",
]
__version__ = "0.1.0"
