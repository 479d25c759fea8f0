"""xol: the reference core."""
