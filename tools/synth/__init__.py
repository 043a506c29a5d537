"""Research and benchmark drivers of the simulator (pyroneld.synth), kept outside the package.

Each module is a script, ``python tools/synth/NAME.py --help``: ``evaluate`` (trackers against
the raw network output on the named scenarios, docs/EVALUATION.md), ``bench`` (synthetic frames
per second, docs/SYNTH.md) and ``compare_sample`` (the synthetic maps measured beside the CULane
sample's, docs/SYNTH.md). The tests import them with ``tools/`` on ``sys.path``.
"""
