"""Trains of drops for the pressure scheme: several drops on one strip, each its own pressure
polynomial, the strip continuous through the dry gaps between them."""
