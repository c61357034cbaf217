//! The rotorbed FMU's FMI 2.0 functions: the shell over the rotorbed model.
rotorbed_fmu::export_fmi2!(rotorbed_fmu::rotorbed::Rotorbed);
