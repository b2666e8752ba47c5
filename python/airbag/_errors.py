"""The exceptions of ``airbag``: every error the core reports arrives as one of these."""

from __future__ import annotations

from typing import NamedTuple, Optional, Sequence, Tuple


class Problem(NamedTuple):
    """One thing wrong with a design: the field ``path`` (e.g. ``bags[0].vents[1].min_pressure_pa``)
    and what is wrong with it, with the offending value."""

    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.path}: {self.message}" if self.path else self.message


class AirbagError(Exception):
    """Base class of the package's exceptions."""


class DesignError(AirbagError, ValueError):
    """A bad design, parameter path or value.

    ``problems`` lists every problem with its field path; for a file or text that does not
    parse, ``line`` and ``column`` locate the error (1-based) and the message names the source.
    """

    def __init__(
        self,
        message: str,
        problems: Sequence[Tuple[str, str]] = (),
        at: Optional[Tuple[int, int]] = None,
    ) -> None:
        super().__init__(message, list(problems), at)
        self.message = message
        self.problems = [Problem(*p) for p in problems]
        self.line, self.column = at if at is not None else (None, None)

    def __str__(self) -> str:
        return self.message


class SimulationError(AirbagError, RuntimeError):
    """A valid design whose run failed: the solver's step cap, or the integrator."""


class OutputError(AirbagError, ValueError):
    """An output key that the design's runs do not report; the message lists the keys there are."""


class StudyError(AirbagError, ValueError):
    """A sweep, dispersion or landing-envelope spec that cannot run."""


class InternalError(AirbagError, RuntimeError):
    """A bug in the core (a Rust panic), caught at the boundary instead of crashing Python."""
