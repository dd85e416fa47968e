"""The cases of the hostile-input harness (``tests/benchmarks/hostile.py``), one module per
class of failure: wrong answers, thrown-away work, loaders, accepted nonsense, the Python
API, signals and full disks, misbehaving ``-p`` modules, every command's own arguments, and
seeded random families. :func:`all_cases` gathers them; every case names its command and
the outcomes it may have (:mod:`hostile_cases.case`)."""
