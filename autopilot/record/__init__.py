"""The flight log on disk: ``flight.csv`` and ``summary.json`` written and read."""
