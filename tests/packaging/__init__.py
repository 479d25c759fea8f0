"""Packaging: the wheel, its contents and the install logs (issue 31)."""
