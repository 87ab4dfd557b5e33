//! The example FMU `Oscillator`: the layer's own model, exported with one line.

fmi2::export_fmus!(fmi2::example::Oscillator);
