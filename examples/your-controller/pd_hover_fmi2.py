"""The PD hover controller (pd_law.py) as an FMI 2.0 Co-Simulation FMU, with PythonFMU:

    pythonfmu build -f pd_hover_fmi2.py pd_law.py --no-external-tool   # writes PdHover.fmu

Its inputs and outputs carry the names of the controller contract (docs/your-controller.md), so
it wires to the plant by name. It runs its law once per doStep, at the step's start, on the
inputs held there (as the shipped controllers do at a 1 ms step).
"""

from pd_law import PdHoverLaw
from pythonfmu import Fmi2Causality, Fmi2Slave, Real

INPUTS = ("x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r", "tau_cd_x", "tau_cd_y", "tau_cd_z")
OUTPUTS = ("F", "tau_x", "tau_y", "tau_z")


class PdHover(Fmi2Slave):
    author = "aerialfmu examples"
    description = "Cascaded PD hover controller (Python, PythonFMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.law = PdHoverLaw()
        for name in INPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name, start in zip(OUTPUTS, self.law.hover()):
            setattr(self, name, start)
            self.register_variable(Real(name, causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        measurement = {name: getattr(self, name) for name in INPUTS}
        for name, value in zip(OUTPUTS, self.law.update(current_time, measurement)):
            setattr(self, name, value)
        return True
