//! The example FMU `Oscillator`: the layer's own model, exported to both standards.

fmi2::export_fmus!(oscillator::Oscillator);
fmi3::export_fmus!(oscillator::Oscillator);
