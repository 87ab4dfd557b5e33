"""The PD hover controller (pd_law.py) as an FMI 3.0 Co-Simulation FMU, with PythonFMU3:

    pythonfmu3 build -f pd_hover_fmi3.py pd_law.py --no-external-tool   # writes PdHover3.fmu

The same law and names as pd_hover_fmi2.py.
"""

from pd_law import PdHoverLaw
from pythonfmu3 import Float64, Fmi3Causality, Fmi3Slave, Fmi3Variability

INPUTS = ("x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r", "tau_cd_x", "tau_cd_y", "tau_cd_z")
OUTPUTS = ("F", "tau_x", "tau_y", "tau_z")


class PdHover3(Fmi3Slave):
    author = "aerialfmu examples"
    description = "Cascaded PD hover controller (Python, PythonFMU3)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.law = PdHoverLaw()
        self.time = 0.0
        self.register_variable(
            Float64("time", causality=Fmi3Causality.independent, variability=Fmi3Variability.continuous)
        )
        for name in INPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Float64(name, causality=Fmi3Causality.input, start=0.0))
        for name, start in zip(OUTPUTS, self.law.hover()):
            setattr(self, name, start)
            self.register_variable(Float64(name, causality=Fmi3Causality.output))

    def do_step(self, current_time, step_size):
        measurement = {name: getattr(self, name) for name in INPUTS}
        for name, value in zip(OUTPUTS, self.law.update(current_time, measurement)):
            setattr(self, name, value)
        return True
