"""The base of every block of a problem file."""
from pydantic import BaseModel, ConfigDict


class Strict(BaseModel):
    """Base of every block of a problem file: unknown keys are refused, values are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)
