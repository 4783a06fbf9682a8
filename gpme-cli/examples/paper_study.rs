//! The paper's study: the 4-link manipulator for 1 s, with and without LuGre friction.
//!
//! `cargo run --release -p gpme-cli --example paper_study`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let start = std::time::Instant::now();
    let cases = gpme_cli::study::paper_study()?;
    for case in &cases {
        let s = case.recorder.summary();
        let label = if case.friction { "with friction" } else { "without friction" };
        match &case.outcome {
            Ok(end) => println!(
                "{label:>17}: q(1 s) = [{:.6}, {:.6}, {:.6}, {:.6}], max |Phi| {:.2e}, max |dPhi/dt| {:.2e}, friction iterations <= {}, energy balance error {:.2e} J",
                end.q[0], end.q[1], end.q[2], end.q[3], s.max_phi, s.max_phi_dot, case.max_friction_iterations, s.energy_balance_error
            ),
            Err(e) => println!("{label:>17}: stopped: {e}"),
        }
    }
    println!("both cases in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    Ok(())
}
