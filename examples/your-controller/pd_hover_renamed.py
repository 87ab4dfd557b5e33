"""The PD hover controller with names of its own (as a controller from another tool would
have them), FMI 2.0 with PythonFMU:

    pythonfmu build -f pd_hover_renamed.py pd_law.py --no-external-tool   # writes PdHoverRenamed.fmu

Wired to the plant by the mapping renamed.toml beside it:

    aerialfmu-scenario run --controllers PdHoverRenamed.fmu --config renamed.toml
"""

from pd_law import PdHoverLaw
from pythonfmu import Fmi2Causality, Fmi2Slave, Real

#: This FMU's input -> the contract's name (the plant output it reads).
INPUTS = {
    "pos_n": "x", "pos_e": "y", "pos_d": "z",
    "vel_n": "vx", "vel_e": "vy", "vel_d": "vz",
    "roll": "phi", "pitch": "theta", "yaw": "psi",
    "rate_p": "p", "rate_q": "q", "rate_r": "r",
    "arm_torque_x": "tau_cd_x", "arm_torque_y": "tau_cd_y", "arm_torque_z": "tau_cd_z",
}  # fmt: skip
OUTPUTS = ("thrust", "torque_roll", "torque_pitch", "torque_yaw")  # F, tau_x, tau_y, tau_z


class PdHoverRenamed(Fmi2Slave):
    author = "aerialfmu examples"
    description = "Cascaded PD hover controller with its own variable names (Python, PythonFMU)"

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
        measurement = {contract: getattr(self, name) for name, contract in INPUTS.items()}
        for name, value in zip(OUTPUTS, self.law.update(current_time, measurement)):
            setattr(self, name, value)
        return True
