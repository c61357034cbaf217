//! Any rotor file's FMU, FMI 2.0 functions: the shell over the rotor-file model,
//! which reads its rotor from the FMU's resources.
rotorbed_fmu::export_fmi2!(rotorbed_fmu::rotor_file::RotorFile);
