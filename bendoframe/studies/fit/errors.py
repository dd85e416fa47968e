"""The one error of the fit's inputs: a track, a free key or its bounds that make no sense."""


class FitInputError(ValueError):
    """Bad input to a fit; the message is one line naming the file, column or key."""
