"""Writes the seed corpus of the fuzz targets (fuzz/corpus/<target>/).

The seeds are the conformance suites' main call sequences (instantiate, set up, initialize,
set inputs, step, read outputs, get/serialize/restore FMU states; for the plant the Model
Exchange sequence too), written in the harness's input language (fuzz/src/v2.rs, v3.rs:
one byte per choice, read in call order). Run: python3 fuzz/make_seeds.py
"""

from pathlib import Path

CORPUS = Path(__file__).parent / "corpus"
# Library -> (number of models, whether the first model has Model Exchange).
LIBRARIES = {"plant": (1, True), "controller": (3, False), "sensors": (1, False), "example": (1, False)}
ZERO = [7]  # Input::f64 selector 7: 0.0
QUARTER = [13, 4]  # selector 13, then (4 as i8) * 0.25 = 1.0
STEP = [1]  # Input::step_size selector 1: 0.01


def vrs(n: int, selector: int = 4) -> list[int]:
    """n value references: the first inputs of the call's type (selector 4, index), or the
    first variables of the type (selector 10)."""
    return [n] + [b for i in range(n) for b in (selector, i)]


def v2(model: int, me: bool) -> list[int]:
    """FMI 2.0: valid instantiation, then the conformance suite's sequence."""
    b = [0, model, int(me), 0]  # valid strings, model, ME or CS, logging off
    b += [1, 0, *ZERO, 1, 0, *ZERO]  # fmi2SetupExperiment(no tolerance, start 0, no stop)
    b += [2, 3]  # fmi2EnterInitializationMode, fmi2ExitInitializationMode
    if me:
        b += [22, 1, 23]  # fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode
        b += [25, 1, *STEP]  # fmi2SetTime(t + 0.01)
        b += [27, 1, 2]  # fmi2GetContinuousStates
        b += [26, 1, *(ZERO * 13), 0]  # fmi2SetContinuousStates (zeros: refused or not)
        b += [27, 1, 0]  # fmi2GetDerivatives
        b += [24, 1, 0]  # fmi2CompletedIntegratorStep
        b += [21, 22, 1, 23]  # event iteration
        return b
    b += [7, 0, *vrs(2), 0, 1, *QUARTER, *QUARTER]  # fmi2SetReal
    for _ in range(3):
        b += [8, 1, *STEP, 0]  # fmi2DoStep(t, 0.01)
        b += [6, 0, *vrs(3, 10), 0, 1]  # fmi2GetReal
    b += [9, 1, 1]  # fmi2GetFMUstate
    b += [12, 2, 0, 1, 2]  # fmi2SerializedFMUstateSize + fmi2SerializeFMUstate
    b += [8, 1, *STEP, 0, 10, 2, 0]  # a step, then fmi2SetFMUstate back
    b += [14, 1, 2, 0, 0, 0, 1]  # deserialize a state whose double at offset 0 is NaN
    b += [14, 0, 1]  # deserialize an unchanged state, set it, step
    b += [28, 11, 2, 0, 4]  # check, fmi2FreeFMUstate, fmi2Terminate
    return b


def v3(model: int, me: bool) -> list[int]:
    """FMI 3.0: the same sequences."""
    # valid strings, model, ME or CS, logging off, then (Co-Simulation) earlyReturnAllowed
    b = [0, model, int(me), 0, 7] + ([] if me else [0])
    b += [1, 0, *ZERO, 1, 0, *ZERO, 2]  # fmi3EnterInitializationMode, fmi3ExitInitializationMode
    if me:
        b += [18, 1, 19]  # fmi3UpdateDiscreteStates, fmi3EnterContinuousTimeMode
        b += [21, 1, *STEP]  # fmi3SetTime
        b += [23, 1, 2]  # fmi3GetContinuousStates
        b += [22, 1, *(ZERO * 13), 0]  # fmi3SetContinuousStates
        b += [23, 1, 0, 20, 1, 0]  # fmi3GetContinuousStateDerivatives, CompletedIntegratorStep
        b += [17, 18, 1, 19, 24, 1, 1]  # event iteration, fmi3GetNumberOfContinuousStates
        return b
    b += [6, 1, *vrs(2), 2, *QUARTER, *QUARTER, 1, 0, 0]  # fmi3SetFloat64
    for _ in range(3):
        b += [7, 1, *STEP, 1, 0]  # fmi3DoStep(t, 0.01)
        b += [5, 1, *vrs(3, 10), 2, 1, 0]  # fmi3GetFloat64
    b += [8, 1, 1, 11, 2, 0, 1, 2]  # fmi3GetFMUState, serialize
    b += [7, 1, *STEP, 1, 0, 9, 2, 0]  # a step, then fmi3SetFMUState back
    b += [13, 1, 2, 0, 0, 0, 1, 13, 0, 1]  # deserialize a damaged and an unchanged state
    b += [26, 10, 2, 0, 15, 16, 3]  # check, free, configuration mode, fmi3Terminate
    return b


def fuzzed_instantiation(model: int) -> list[int]:
    """Instantiation from the fuzzer's strings: name, GUID (valid), resource URI."""
    name = [4, *b"fuzz", 0]
    uri = [5, *b"res%20", 0, 1]  # tail, then the prefix selector 1: file:///tmp/
    # fuzzed, model, CS, name, GUID valid, fmuType as asked, all callbacks, URI, loggingOn 0
    return [1, model, 0, 2, *name, 1, 0, 2, *uri, 0, 0, 0, 0]


def main() -> None:
    for library, (models, me) in LIBRARIES.items():
        for standard, sequence in (("fmi2", v2), ("fmi3", v3)):
            folder = CORPUS / f"{library}_{standard}"
            folder.mkdir(parents=True, exist_ok=True)
            seeds = [sequence(k, False) for k in range(models)]
            if me:
                seeds.append(sequence(0, True))
            if standard == "fmi2":
                seeds += [fuzzed_instantiation(k) for k in range(models)]
            for i, seed in enumerate(seeds):
                (folder / f"seed-{i}").write_bytes(bytes(seed))


if __name__ == "__main__":
    main()
