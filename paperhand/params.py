"""The base of every parameter model in paperhand (primitives, conditions, worlds)."""

from pydantic import BaseModel, ConfigDict


class Params(BaseModel):
    """Unknown keys are errors and values are immutable once validated."""

    model_config = ConfigDict(extra="forbid", frozen=True)
