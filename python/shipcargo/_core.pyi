"""Type stubs of the compiled extension module (crates/py). Use the public submodules instead."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

# -- hbm ---------------------------------------------------------------------------------------------
def hbm_validate(spec_json: str) -> None: ...
def hbm_solve(spec_json: str, omega: float, excitation_scale: float = 1.0, stability: bool = True) -> Solution: ...
def hbm_continue(spec_json: str, progress: Optional[Callable[[Dict[str, Any]], Optional[bool]]] = None) -> Branch: ...

class Solution:
    omega: float
    excitation_scale: float
    coefficients: npt.NDArray[np.float64]  # (n_dof, 2H+1)
    amplitude: npt.NDArray[np.float64]  # (n_dof,)
    peak: npt.NDArray[np.float64]  # (n_dof,)
    newton_iterations: int
    residual_norm: float
    stable: Optional[bool]
    floquet_exponents: Optional[npt.NDArray[np.complex128]]
    harmonics: int
    samples: int
    def to_hdf5(self, path: str) -> None: ...

class Branch:
    omega: npt.NDArray[np.float64]  # (n,)
    excitation_scale: npt.NDArray[np.float64]  # (n,)
    coefficients: npt.NDArray[np.float64]  # (n, n_dof, 2H+1)
    amplitude: npt.NDArray[np.float64]  # (n, n_dof)
    peak: npt.NDArray[np.float64]  # (n, n_dof)
    stable: Optional[npt.NDArray[np.bool_]]  # (n,)
    floquet_exponents: Optional[npt.NDArray[np.complex128]]  # (n, m)
    newton_iterations: npt.NDArray[np.uint32]
    residual_norm: npt.NDArray[np.float64]
    step: npt.NDArray[np.float64]
    folds: List[Dict[str, Any]]  # index, omega, excitation_scale, amplitude
    minor_reversals: int  # tangent reversals narrower than fold_resolution, left out of folds
    stability_changes: List[Dict[str, Any]]  # index, omega, excitation_scale, kind, becomes_stable
    termination: str
    termination_json: str
    complete: bool
    stability_note: Optional[str]
    wall_time_s: float
    total_newton_iterations: int
    harmonics: int
    samples: int
    n_dof: int
    settings_json: str
    def to_hdf5(self, path: str) -> None: ...
    def __len__(self) -> int: ...

# -- hydro -------------------------------------------------------------------------------------------
def hydro_read_wamit(paths: Sequence[str], options_json: str) -> HydroDatabase: ...
def hydro_read_table(paths: Sequence[str]) -> HydroDatabase: ...
def hydro_load(path: str) -> HydroDatabase: ...
def hydro_from_arrays(arrays_json: str) -> HydroDatabase: ...

class HydroDatabase:
    omega: npt.NDArray[np.float64]
    heading: npt.NDArray[np.float64]
    dofs: npt.NDArray[np.bool_]
    added_mass: npt.NDArray[np.float64]
    damping: npt.NDArray[np.float64]
    added_mass_zero: Optional[npt.NDArray[np.float64]]
    added_mass_infinite: Optional[npt.NDArray[np.float64]]
    hydrostatic: Optional[npt.NDArray[np.float64]]
    mass_matrix: Optional[npt.NDArray[np.float64]]
    excitation: Optional[npt.NDArray[np.complex128]]
    excitation_dofs: Optional[npt.NDArray[np.bool_]]
    froude_krylov: Optional[npt.NDArray[np.complex128]]
    diffraction: Optional[npt.NDArray[np.complex128]]
    source_rao: Optional[npt.NDArray[np.complex128]]
    reference_point: Tuple[float, float, float]
    rho: float
    g: float
    depth: float
    provenance_json: str
    def to_json(self) -> str: ...
    def added_mass_at(self, omega: float, extrapolate: bool = False) -> npt.NDArray[np.float64]: ...
    def damping_at(self, omega: float, extrapolate: bool = False) -> npt.NDArray[np.float64]: ...
    def excitation_at(self, omega: float, heading: float, extrapolate: bool = False) -> npt.NDArray[np.complex128]: ...
    def rao(self, mass_matrix: Optional[List[List[float]]] = None, mass_properties_json: Optional[str] = None
            ) -> Tuple[npt.NDArray[np.complex128], npt.NDArray[np.bool_], Optional[str]]: ...
    def fit_distributions(self, x: Sequence[float], omega: float, extrapolate: bool = False) -> str: ...
    def pressure_distribution(self, x: Sequence[float], breadth: Sequence[float], draught: Sequence[float],
                              omega: float, heading: float, variant: str = "heave", extrapolate: bool = False) -> str: ...
    def save(self, path: str) -> None: ...

# -- beam --------------------------------------------------------------------------------------------
def beam_model_from_toml(text: str) -> BeamModel: ...
def beam_model_from_json(text: str) -> BeamModel: ...

class BeamModel:
    n_dof: int
    def modal(self, n: int) -> ModalResult: ...
    def static_solve(self) -> Dict[str, Any]: ...

class ModalResult:
    omega: npt.NDArray[np.float64]
    frequency_hz: npt.NDArray[np.float64]
    rigid: npt.NDArray[np.bool_]
    shapes: npt.NDArray[np.float64]  # (n_modes, n_nodes, 3): u, w, theta
    node_x: npt.NDArray[np.float64]
    node_beam: npt.NDArray[np.uint32]
    beam_names: List[str]
    def to_hdf5(self, path: str) -> None: ...
    def __len__(self) -> int: ...

def vessel_load(path: str) -> Vessel: ...

class Vessel:
    @property
    def notes(self) -> List[str]: ...
    @property
    def hull_name(self) -> str: ...
    @property
    def heading_deg(self) -> float: ...
    @property
    def n_dof(self) -> int: ...
    def rao(self, omega: Sequence[float]) -> Dict[str, npt.NDArray[Any]]: ...
    def modes(self, n: int, omega: Optional[float] = None, dry: bool = False) -> Dict[str, npt.NDArray[Any]]: ...
    def still_water(self) -> Dict[str, Any]: ...
    def wave_moment(self, omega: float) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]: ...
