//! The drive FMU's FMI 2.0 functions: the shell over the drive model.
rotorbed_fmu::export_fmi2!(rotorbed_fmu::drive::Drive);
