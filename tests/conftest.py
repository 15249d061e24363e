"""Shared test configuration."""

import matplotlib

# Tests draw with Agg; the labs themselves choose ipympl in their setup cell.
matplotlib.use("Agg")

# Notebooks under fixtures/ are test data (planted submissions), not labs to validate.
collect_ignore_glob = ["fixtures/*", "fixtures/**/*"]
