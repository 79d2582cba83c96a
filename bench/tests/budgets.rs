//! The instruction budgets hold: every absorber FMU of dist/ (FMI 2.0) and
//! dist/fmi3, every scenario and step, counted under callgrind, within 5 %
//! of its figure in bench/budgets.json and within its goal (`ehsa-bench
//! budget`; docs/speed.md, "Budgets"). Counts are deterministic: a machine
//! busy with other tests gives the same figures.

use std::process::Command;

#[test]
fn every_case_is_within_its_budget_and_its_goal() {
    let out = Command::new(env!("CARGO_BIN_EXE_ehsa-bench")).arg("budget").output().expect("ehsa-bench runs");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("cases within"), "{stdout}");
}
