# Type stub of the tausynth package (for editors; the package itself is __init__.py over _core).
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import road as road

__version__: str
ArrayLike = npt.ArrayLike
Progress = Optional[Callable[[Dict[str, Any]], Any]]
PathLike = Union[str, os.PathLike]

def versions() -> Dict[str, str]: ...

class Record:
    def __getattr__(self, name: str) -> Any: ...
    def __getitem__(self, key: str) -> Any: ...
    def keys(self) -> List[str]: ...
    def get(self, key: str, default: Any = ...) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Plant:
    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C1: np.ndarray
    D12: np.ndarray
    C2: Optional[np.ndarray]
    n: int
    m: int
    type: str
    config_path: Optional[str]
    gain: Optional[np.ndarray]
    def __init__(self, A: ArrayLike, B1: Optional[ArrayLike] = ..., B2: Optional[ArrayLike] = ...,
                 C1: Optional[ArrayLike] = ..., D12: Optional[ArrayLike] = ..., C2: Optional[ArrayLike] = ...) -> None: ...
    @classmethod
    def quarter_car(cls, alpha: float = ..., beta: float = ..., C2: Optional[ArrayLike] = ..., **params: float) -> "Plant": ...
    @classmethod
    def from_config(cls, path: PathLike) -> "Plant": ...
    @classmethod
    def from_statespace(cls, sys: Any, disturbance: Sequence[int], control: Sequence[int],
                        performance: Optional[Sequence[int]] = ..., measured: Optional[Sequence[int]] = ...) -> "Plant": ...
    def to_dict(self) -> Dict[str, Any]: ...

class Controller:
    type: str
    order: int
    structure: Optional[np.ndarray]
    structure_Ac: Optional[np.ndarray]
    structure_Bc: Optional[np.ndarray]
    structure_Cc: Optional[np.ndarray]
    K: Optional[np.ndarray]
    F: Optional[np.ndarray]
    Ac: Optional[np.ndarray]
    Bc: Optional[np.ndarray]
    Cc: Optional[np.ndarray]
    Dc: Optional[np.ndarray]
    given: bool
    def __init__(self, type: str = ..., order: Optional[int] = ..., structure: Optional[ArrayLike] = ...,
                 structure_Ac: Optional[ArrayLike] = ..., structure_Bc: Optional[ArrayLike] = ...,
                 structure_Cc: Optional[ArrayLike] = ..., F: Optional[ArrayLike] = ..., Ac: Optional[ArrayLike] = ...,
                 Bc: Optional[ArrayLike] = ..., Cc: Optional[ArrayLike] = ..., Dc: Optional[ArrayLike] = ...) -> None: ...

class Robust:
    intervals: Dict[str, Tuple[float, float]]
    plants: Optional[List[Union[Plant, Dict[str, ArrayLike]]]]
    grid: Optional[int]
    cells: Optional[int]
    def __init__(self, plants: Optional[Sequence[Union[Plant, Dict[str, ArrayLike]]]] = ..., grid: Optional[int] = ...,
                 cells: Optional[int] = ..., **intervals: Tuple[float, float]) -> None: ...

class Bump:
    height: float
    length: float
    speed: float
    def __init__(self, height: float = ..., length: float = ..., speed: float = ...) -> None: ...

class RandomRoad:
    seed: int
    def __init__(self, seed: int = ...) -> None: ...

class ProfileRoad:
    profile: road.Profile
    speed: float
    def __init__(self, profile: Union[road.Profile, ArrayLike], speed: float = ..., dx: Optional[float] = ...) -> None: ...

class Design:
    plant: Optional[Plant]
    certified: bool
    K: Optional[np.ndarray]
    gamma: float
    tau_bar: float
    method: str
    certificate_margin: float
    margin: Record
    matrices: Dict[str, np.ndarray]
    validation: Optional[Record]
    conservatism: Optional[Record]
    solver: Record
    termination: Optional[str]
    warnings: List[Dict[str, str]]
    diagnosis: Optional[str]
    certificate_message: str
    controller: Optional[Controller]
    worst_case: Optional[Record]
    robust: Optional[Record]
    cells: List[Record]
    def to_dict(self) -> Dict[str, Any]: ...
    def save(self, path: PathLike) -> None: ...

class CheckResult:
    passed: bool
    certificate_margin: float
    failures: List[str]
    designs: List[Record]
    def to_dict(self) -> Dict[str, Any]: ...

class Analysis(Record):
    delay_margin: float
    stable_intervals: np.ndarray
    taus: np.ndarray
    hinf: np.ndarray
    stable: np.ndarray

class Search:
    plant: Plant
    best_certified: Optional[float]
    not_found_beyond: Optional[float]
    termination: str
    quantity: str
    solves: int
    probes: List[Record]
    conservatism: Optional[Record]
    design: Optional[Design]
    def to_dict(self) -> Dict[str, Any]: ...

class Frontier(Search):
    tau_bar: np.ndarray
    gamma_min: np.ndarray
    certified: np.ndarray
    points: List[Record]

class Simulation(Record):
    ok: bool
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    z: np.ndarray
    y: np.ndarray

class RmsResult(Record):
    tau: np.ndarray
    rms: Dict[str, np.ndarray]
    open_loop: Dict[str, float]
    open_loop_stable: bool

class SweepResult(Record): ...

def design(plant: Plant, gamma: Optional[float] = ..., tau_bar: Optional[float] = ..., method: Optional[str] = ..., *,
           min_gamma: bool = ..., min_margin: Optional[float] = ..., order: Optional[int] = ..., pieces: Optional[int] = ...,
           time_limit: float = ..., seed: int = ..., random_starts: int = ..., max_iter: int = ..., solver: str = ...,
           paper_seeds: bool = ..., ipopt_print_level: int = ..., validate: bool = ..., progress: Progress = ...,
           controller: Optional[Controller] = ..., robust: Optional[Robust] = ...) -> Design: ...
def load(path: PathLike) -> Design: ...
def check(design: Union[PathLike, Design], min_margin: float = ..., eps: float = ..., validate: bool = ...,
          config: Optional[PathLike] = ..., *, progress: Progress = ...) -> CheckResult: ...
def analyze(plant: Plant, K: Optional[Union[ArrayLike, Design]] = ..., taus: Optional[ArrayLike] = ...,
            tau_max: Optional[float] = ..., points: Optional[int] = ..., *, controller: Optional[Controller] = ...,
            robust: Optional[Robust] = ..., tau_bar: Optional[float] = ...) -> Analysis: ...
def certify(plant: Plant, K: Optional[Union[ArrayLike, Design]] = ..., gamma: Optional[float] = ...,
            tau_bar: Optional[float] = ..., method: str = ..., order: Optional[int] = ..., pieces: Optional[int] = ...,
            solver: str = ..., max_iter: int = ..., *, controller: Optional[Controller] = ..., robust: Optional[Robust] = ...,
            progress: Progress = ...) -> Design: ...
def search_max_tau_bar(plant: Plant, gamma: Optional[float] = ..., method: Optional[str] = ...,
                       gain: Optional[Union[ArrayLike, Design]] = ..., tol: float = ..., *, algorithm: str = ...,
                       time_limit: float = ..., seed: int = ..., random_starts: int = ..., max_iter: int = ...,
                       solver: str = ..., order: Optional[int] = ..., pieces: Optional[int] = ..., paper_seeds: bool = ...,
                       validate: bool = ..., progress: Progress = ...) -> Search: ...
def search_min_gamma(plant: Plant, tau_bar: Optional[float] = ..., method: Optional[str] = ...,
                     gain: Optional[Union[ArrayLike, Design]] = ..., rel_tol: float = ..., *, algorithm: str = ...,
                     time_limit: float = ..., seed: int = ..., random_starts: int = ..., max_iter: int = ...,
                     solver: str = ..., order: Optional[int] = ..., pieces: Optional[int] = ..., paper_seeds: bool = ...,
                     validate: bool = ..., progress: Progress = ...) -> Search: ...
def frontier(plant: Plant, tau_bar_max: Optional[float] = ..., points: int = ..., method: Optional[str] = ...,
             gain: Optional[Union[ArrayLike, Design]] = ..., *, time_limit: float = ..., seed: int = ...,
             random_starts: int = ..., max_iter: int = ..., solver: str = ..., order: Optional[int] = ...,
             pieces: Optional[int] = ..., paper_seeds: bool = ..., validate: bool = ..., progress: Progress = ...) -> Frontier: ...
def simulate(plant: Plant, K: Union[ArrayLike, Design], tau: float = ...,
             road: Optional[Union[Bump, RandomRoad, ProfileRoad]] = ...,
             t_end: Optional[float] = ..., dt: float = ...) -> Simulation: ...
def rms(plant: Plant, K: Union[ArrayLike, Design], taus: ArrayLike, method: str = ..., runs: Optional[int] = ...,
        seed: Optional[int] = ...) -> RmsResult: ...
def sweep(config: PathLike, out: Optional[PathLike] = ..., jobs: int = ..., resume: bool = ..., method: Optional[str] = ...,
          shard: str = ..., *, seed: int = ..., random_starts: int = ..., max_iter: int = ..., solver: str = ...,
          time_limit: float = ..., paper_seeds: bool = ..., validate: bool = ..., progress: Progress = ...) -> SweepResult: ...
