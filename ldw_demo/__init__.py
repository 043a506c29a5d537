"""ldw_demo: lane departure warning from RONELDv2's tracked ego lanes, sent as CAN frames.

Per frame: the tracker's ego lanes (pyroneld) are back-projected onto the road with the
project's one camera model (pyroneld.camera), filtered into the vehicle's position in its
lane (offset, lane width, distance and time to line crossing per side, rate of departure),
judged by the warning rules (speed gate, turn signal, availability, the ISO 17361 warning zone)
and sent with python-can as LDW_Status and lane geometry frames packed by cantools from
``ldw.dbc``, E2E-protected (AUTOSAR Profile 2). ``ldw-demo`` (or ``python -m ldw_demo``) runs
it on a built-in synthetic drive or a CULane clip; docs/LDW.md describes every rule and its
source.

The application needs the ``ldw`` extra (python-can, cantools and the tools' OpenCV, SciPy,
Matplotlib, tqdm); without it, importing any part of it says so in one message.
"""

from pyroneld.optional import require

__version__ = "0.1.0"

for _module in ("can", "cantools", "cv2", "scipy", "matplotlib", "tqdm"):
    require(_module, "ldw")
