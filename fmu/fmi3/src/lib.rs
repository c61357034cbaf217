//! The rotorbed FMU's FMI 3.0 functions: the shell over the rotorbed model.
rotorbed_fmu::export_fmi3!(rotorbed_fmu::rotorbed::Rotorbed);
