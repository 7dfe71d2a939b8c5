"""What a flight log says: settling, metrics, the verdict and the judges of missions and routes."""
