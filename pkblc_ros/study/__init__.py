"""Monte Carlo study: validated config, runner (process pool or Dask), tuning, report, figures."""
