"""One vehicle of the train: a rigid mass with its brake, distributor and running resistance."""

from __future__ import annotations

from pydantic import Field, model_validator

from brakewave.components.adhesion import WheelSlideProtection
from brakewave.components.base import Component, FieldError, Fraction, Length, Mass
from brakewave.components.brake import (
    BrakeEquipment,
    DiscBrake,
    Distributor,
    EddyCurrentBrake,
    TrackBrake,
)
from brakewave.components.resistance import NoResistance, Resistance

__all__ = ["Vehicle"]


class Vehicle(Component):
    """A vehicle (seed eq. 1: one rigid mass m_i).

    The inertia in the equation of motion is ``mass_total + rotating_mass_fraction · mass``
    (the wheelsets rotate, the payload ``load`` does not); gravity and resistance act on
    ``mass_total = mass + load``.
    """

    name: str = Field("vehicle", description="Library name.")
    description: str = ""
    source: str = ""
    mass: Mass = Field(..., gt=0.0, le=1.0e6, description="Vehicle mass (tare or total) [kg].")
    load: Mass = Field(0.0, ge=0.0, le=1.0e6, description="Payload added to mass [kg].")
    rotating_mass_fraction: Fraction = Field(
        0.048,
        ge=0.0,
        le=0.5,
        description="Equivalent rotating mass / mass (without the load, which does not "
        "rotate) [-]; 4.8 % for a disc-braked coach (EN 14531-1 example, physics.md §3.2).",
    )
    length: Length = Field(
        26.0, gt=0.0, le=100.0, description="Length over buffers [m]; 26 m (seed)."
    )
    axles: int = Field(4, ge=1, le=16, description="Number of axles [-]; 4 (seed).")
    brake: BrakeEquipment | None = Field(
        default_factory=DiscBrake,
        discriminator="kind",
        description="Friction brake, 'disc' or 'block' by `kind`; None ('none' in a file) for "
        "an unbraked vehicle, which also removes a brake inherited through `extends`.",
    )
    distributor: Distributor = Field(default_factory=Distributor)
    wsp: WheelSlideProtection | None = Field(
        None,
        description="Wheel-slide protection; with the track's adhesion it limits the "
        "friction brake (an unprotected vehicle is not adhesion-limited). None ('none' in a "
        "file, which removes one inherited through `extends`): no WSP.",
    )
    track_brake: TrackBrake | None = Field(
        None,
        description="Magnetic track brake, acting with emergency commands. None ('none' in "
        "a file, which removes one inherited through `extends`): no track brake.",
    )
    eddy_current_brake: EddyCurrentBrake | None = Field(
        None,
        description="Linear eddy-current brake, acting with emergency commands (not together "
        "with a track brake: both sit between the wheels of the bogie). None ('none' in a "
        "file, which removes one inherited through `extends`): no eddy-current brake.",
    )
    resistance: Resistance = Field(default_factory=NoResistance)
    coupling: str = Field(
        "uic-buffers-110mm-screw-coupling",
        description=(
            "Name of the coupling at this vehicle's rear end (library or the file's "
            "[couplings] tables), read when a scenario file builds the train; a Train "
            "built in Python takes its couplings from Train.couplings."
        ),
    )

    @model_validator(mode="after")
    def _one_rail_brake(self) -> Vehicle:
        if self.track_brake is not None and self.eddy_current_brake is not None:
            raise FieldError(
                "a vehicle has either a track_brake or an eddy_current_brake, not both",
                key="eddy_current_brake",
                valid="'none' when the vehicle has a track_brake (or set track_brake = 'none')",
            )
        return self

    @property
    def mass_total(self) -> float:
        """Mass including payload [kg]."""
        return self.mass + self.load
