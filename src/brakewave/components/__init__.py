"""Validated parameter objects. They carry and check parameters; they hold no algorithms."""

from brakewave.components.brake import BrakeEquipment, DiscBrake, Distributor, FillingTable
from brakewave.components.coupling import Coupling, CouplingSide
from brakewave.components.resistance import Davis, NoResistance, Resistance, Specific
from brakewave.components.track import GradientProfile, Track
from brakewave.components.vehicle import Vehicle

__all__ = [
    "BrakeEquipment",
    "Coupling",
    "CouplingSide",
    "Davis",
    "DiscBrake",
    "Distributor",
    "FillingTable",
    "GradientProfile",
    "NoResistance",
    "Resistance",
    "Specific",
    "Track",
    "Vehicle",
]
