"""The physics toolkit for discretiser authors: what every scheme of the paper's model needs.

- :mod:`~bendoframe.toolkit.matching` - the dry regions: end conditions transported to the menisci (eq. S16)
- :mod:`~bendoframe.toolkit.effect_terms` - a model's effects sorted by the terms they contribute
- :mod:`~bendoframe.toolkit.fd_weights` - finite-difference weights on arbitrary stencils
- :mod:`~bendoframe.toolkit.jacobian` - sparse Jacobians by complex step over column groups

The switches of contact-angle hysteresis (pin, unpin, turn) come with the protocol a scheme
implements for them, :class:`~bendoframe.interfaces.pinnable.PinnableSystem`.

It builds only on :mod:`bendoframe.interfaces`; plugins may import it, and nothing in it knows
how a run is stepped.
"""
