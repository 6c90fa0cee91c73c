"""The work-precision report's parts (scripts/work_precision.py): the scene families, the runner,
the page."""
