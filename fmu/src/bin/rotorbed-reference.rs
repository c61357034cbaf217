//! The core run directly, for comparison with the FMU: reads lines
//! `interval speed [start]` (s, rad/s, rad/s) from stdin and steps the
//! simulator with each: the core's ramp to `speed` from its present speed,
//! or, with `start`, after a jump of the speed to `start` (`start` =
//! `speed`: held at that speed; `Simulator::step_from`). Prints the outputs
//! before the first step and after each step as one JSON array a line, in
//! the order of the FMU's outputs (the 13 reals, then `rub.contact` as 0/1). Parameters: `name=value` arguments (dotted names
//! of the core's table; Booleans as true/false).

use std::io::{BufRead, Write};

use rotorbed_core::params::BOOLEAN_PARAMETERS;
use rotorbed_core::{Outputs, Parameters, Simulator};
use rotorbed_fmu::rotorbed::REAL_OUTPUTS;

fn line(o: &Outputs) -> String {
    let mut v: Vec<String> = REAL_OUTPUTS.iter().map(|r| format!("{:?}", (r.get)(o))).collect();
    v.push(if o.rub_contact { "1".into() } else { "0".into() });
    format!("[{}]", v.join(", "))
}

fn main() {
    let mut p = Parameters::default();
    let args: Vec<String> = std::env::args().skip(1).collect();
    // Booleans first, as the FMU does.
    for pass in 0..2 {
        for a in &args {
            let (name, value) = a.split_once('=').expect("arguments are name=value");
            if let Some(b) = BOOLEAN_PARAMETERS.iter().find(|b| b.name == name) {
                if pass == 0 {
                    (b.set)(&mut p, value == "true" || value == "1");
                }
            } else if pass == 1 {
                assert!(p.set_real(name, value.parse().expect("a number")), "no parameter `{name}`");
            }
        }
    }
    let mut sim = Simulator::new(p).unwrap_or_else(|e| panic!("{e}"));
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(out, "{}", line(&sim.outputs())).unwrap();
    for l in std::io::stdin().lock().lines() {
        let l = l.unwrap();
        let mut f = l.split_whitespace().map(|x| x.parse::<f64>().expect("a number"));
        let (Some(h), Some(w)) = (f.next(), f.next()) else { continue };
        match f.next() {
            Some(start) => sim.step_from(h, start, w),
            None => sim.step(h, w),
        }
        .unwrap_or_else(|e| panic!("{e}"));
        writeln!(out, "{}", line(&sim.outputs())).unwrap();
    }
}
