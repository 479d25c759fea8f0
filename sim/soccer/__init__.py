"""soccer"""
