"""The code behind scripts/report (one sweep), a module a job. The script puts its own
directory on sys.path, which makes this package and scripts/grid.py importable.

  bootstrap        the per-seed means and their bootstrap intervals
  sweep            a sweep's runs: reading them, their metrics, the checks of their configs
  reference        the TorchGRL reference logs and their numbers
  sweep_figures    report's curves and action-share bars
  sweep_markdown   report.md
  plotting         matplotlib on the file-only back end, imported only to draw
"""
