from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

from ._rotorfault import (
    Case as Case,
    CaseError as CaseError,
    NumericalError as NumericalError,
    __version__ as __version__,
    case_to_ross_toml as case_to_ross_toml,
    load_case as load_case,
    ross_to_case_toml as ross_to_case_toml,
)

Overrides = Union[Mapping[str, Any], Sequence[str], None]

def sweep(
    case: Case,
    params: Union[str, Sequence[str]],
    *,
    set: Overrides = None,
    threads: Optional[int] = None,
    out: Union[str, PathLike[str], None] = None,
    resume: bool = False,
    frame: bool = False,
    **run: Any,
) -> Any:
    """list[dict] of points (the fields of `sweep --json`), or a pandas DataFrame with frame=True."""

def to_frame(rows: Any) -> Any: ...
def from_ross(rotor_or_path: Any, *, set: Overrides = None) -> Case: ...
def to_ross(case: Case, path: Union[str, PathLike[str], None] = None) -> Tuple[str, list[str]]: ...
