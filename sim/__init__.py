"""xol.sim"""
