"""Monte Carlo campaigns of a dispersed mission (``autopilot campaign``; docs/campaigns.md).

- :mod:`~autopilot.campaign.spec`: the campaign file, its dispersions and criteria;
- :mod:`~autopilot.campaign.paths`: paths into a mission document (``a.b[i]``, ``[*]``);
- :mod:`~autopilot.campaign.draws`: each run's draws from (seed, run) alone, and its
  dispersed mission, validated before anything flies;
- :mod:`~autopilot.campaign.worker`: one run, flown inside a worker process;
- :mod:`~autopilot.campaign.engine`: Dask distributed (the only module that imports it);
- :mod:`~autopilot.campaign.report`: ``results.csv``, ``summary.json``, the run files;
- :mod:`~autopilot.campaign.plots`: histograms, envelopes, scatter plots;
- :mod:`~autopilot.campaign.command`: the command line.
"""
