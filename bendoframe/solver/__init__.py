"""The solver layer: how a semi-discrete system is advanced in time.

A controller steps one stepper, chosen by the system, and observers watch the run (events,
state changes, profiles, guards, progress) without the stepper knowing them. Plugins never
import this layer: a discretiser hands over a system, and the run is the core's business.
"""
