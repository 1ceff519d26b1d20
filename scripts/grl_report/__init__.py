"""The code behind scripts/report (one sweep, or a --grid sweep's combinations) and
scripts/plot-episode (one episode), a module a job. The scripts put their own directory on
sys.path, which makes this package and scripts/grid.py importable.

  bootstrap        the per-seed means and their bootstrap intervals
  sweep            a sweep's runs: reading them, their scenario and metrics, the checks of
                   their configs
  reference        the TorchGRL reference logs and their numbers
  sweep_figures    report's curves and action-share bars
  sweep_markdown   report.md
  grid_sweep       a --grid sweep: its combinations, their runs, the checks of their values
  grid_markdown    report.md of a --grid sweep: the combinations side by side
  episode_input    plot-episode's input files: fcd.xml, actions.csv, collisions.xml; the
                   scenario of an fcd.xml
  episode          one ramp episode's tracks, lane changes, vehicle ends and action bins
  episode_merge    one merge episode's tracks, lanes across edges, merges, stops and ends
  episode_figures  plot-episode's space-time diagram and action plot (the ramp's; the
                   pieces both scenarios' diagrams share)
  episode_merge_figures  the merge's space-time and lane-time diagrams
  plotting         matplotlib on the file-only back end, imported only to draw (both scripts)
  errors           the one-line message of a file that cannot be read or written (both)
"""
