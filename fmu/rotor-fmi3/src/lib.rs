//! Any rotor file's FMU, FMI 3.0 functions: the shell over the rotor-file model,
//! which reads its rotor from the FMU's resources.
rotorbed_fmu::export_fmi3!(rotorbed_fmu::rotor_file::RotorFile);
