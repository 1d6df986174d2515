# Type stub of tausynth.road.
from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

from . import Record

class Profile:
    z: np.ndarray
    dx: float
    x0: float
    psd: Optional[Record]
    iso8608_class: Optional[str]
    x: np.ndarray
    length: float
    def __init__(self, z: npt.ArrayLike, dx: float, x0: float = ..., psd: Optional[Record] = ...,
                 iso8608_class: Optional[str] = ...) -> None: ...

def generate(iso: Optional[str] = ..., length: float = ..., dx: float = ..., seed: int = ..., Sg0: Optional[float] = ...,
             n1: Optional[float] = ..., n2: Optional[float] = ..., Omega0: Optional[float] = ...) -> Profile: ...
def fit(road: "Profile | npt.ArrayLike", dx: Optional[float] = ..., *, Omega0: Optional[float] = ...,
        band: Optional[Tuple[float, float]] = ..., loss: str = ..., segment: Optional[float] = ...,
        despike: Optional[bool] = ...) -> Record: ...
