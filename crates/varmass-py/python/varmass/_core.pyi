"""Type stubs of the extension module ``varmass._core`` (Rust, pyo3). The
public API is the Python package ``varmass``; these are its building
blocks."""

from os import PathLike
from typing import Any, Optional, Union

__version__: str

class ScenarioError(ValueError):
    file: str
    line: Optional[int]
    column: Optional[int]
    message: str
    expected: Optional[str]
    help: Optional[str]

class SolveError(RuntimeError):
    message: str
    time: float
    state: dict[str, float]

_Value = Union[bool, int, float, str]

class Scenario:
    @property
    def path(self) -> str: ...
    @property
    def text(self) -> str: ...
    def describe(self) -> str: ...
    def with_overrides(self, overrides: list[tuple[str, _Value]]) -> Scenario: ...
    def run(
        self,
        overrides: list[tuple[str, _Value]],
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        trajectory: bool = True,
    ) -> tuple[str, list[tuple[str, str]], int, bytes]: ...

def load(path: Union[str, PathLike[str]]) -> Scenario: ...
def loads(text: str, path: Union[str, PathLike[str], None] = None) -> Scenario: ...
def examples() -> list[tuple[str, str]]: ...
def example(name: str) -> Scenario: ...
def motor(path: Union[str, PathLike[str]]) -> str: ...
def monte_carlo(
    scenario: Scenario,
    samples: int,
    seed: int,
    out: Union[str, PathLike[str]],
    threads: Optional[int] = None,
    shard: Optional[tuple[int, int]] = None,
    until_sem: Optional[str] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> tuple[str, bool]: ...
def merge(dirs: list[str], out: Union[str, PathLike[str]]) -> str: ...
