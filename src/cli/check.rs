use clap::Args;
use firefront::landscape::Landscape;
use firefront::scenario::Scenario;
use firefront::Result;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML), or a landscape: FARSITE `.lcp`, GeoTIFF `.tif`/`.tiff`, a directory
    /// of LANDFIRE layer GeoTIFFs, or `demo`; or a FARSITE/FlamMap inputs file (`.input`).
    pub file: PathBuf,
}

pub fn run(a: CheckArgs) -> Result<()> {
    if a.file.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("input")) {
        return check_farsite_inputs(&a.file);
    }
    if Landscape::is_landscape_path(&a.file) {
        let l = Landscape::open(&a.file.to_string_lossy())?;
        l.require_known_fuels(&[])?;
        print!("{}", firefront::landscape::summary::summary(&l));
        return Ok(());
    }
    let text = firefront::budget::read_text_limited(&a.file, firefront::limits::MAX_SCENARIO_BYTES)?;
    if firefront::scenario::landscape::is_landscape_scenario(&text) {
        let s = firefront::scenario::landscape::LandscapeScenario::from_file(&a.file)?;
        let l = Landscape::open(&s.landscape.file)?;
        l.require_known_fuels(&s.fuel_models.iter().map(|m| m.number).collect::<Vec<_>>())?;
        for p in s.paths() {
            if !p.exists() {
                return Err(firefront::Error::Invalid {
                    path: a.file.display().to_string(),
                    problems: vec![format!("{}: no such file", p.display())],
                });
            }
        }
        println!("{}: ok (landscape scenario on {})", a.file.display(), l.source);
        return Ok(());
    }
    let s = Scenario::from_file(&a.file)?;
    // Rasters named by the file must also be readable.
    s.true_inputs(s.seed)?;
    println!("{}: ok (scenario `{}`)", a.file.display(), s.name);
    Ok(())
}

/// A FARSITE/FlamMap inputs file: what `spread --farsite-input` would take from it, its notices,
/// and whether the files it names are there.
fn check_farsite_inputs(path: &std::path::Path) -> Result<()> {
    let f = firefront::weather::farsite_inputs::read_farsite_inputs(path)?;
    let named =
        [&f.moisture_file, &f.weather_file, &f.daily_weather_file, &f.atm_file, &f.ignition_file, &f.barrier_file];
    let missing: Vec<String> = named
        .iter()
        .filter_map(|p| p.as_ref())
        .filter(|p| !p.exists())
        .map(|p| format!("{}: no such file", p.display()))
        .collect();
    if !missing.is_empty() {
        return Err(firefront::Error::Invalid { path: path.display().to_string(), problems: missing });
    }
    let opt = |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |v| format!("{v} {unit}"));
    println!("{}: ok (FARSITE/FlamMap inputs file)", path.display());
    println!("  run: {} from {}", opt(f.minutes, "min"), f.start_clock.as_deref().unwrap_or("(no clock)"));
    println!(
        "  time step {}, visible step {}, distance resolution {}, perimeter resolution {}",
        opt(f.timestep_min, "min"),
        opt(f.visible_step_min, "min"),
        opt(f.distance_res_m, "m"),
        opt(f.perimeter_res_m, "m")
    );
    let moisture = match (&f.moisture, &f.moisture_file) {
        (Some(t), _) => match (t.table.by_model.len(), t.default_given) {
            (0, _) => "one set for every fuel model (a model-0 row)".to_string(),
            (n, true) => format!("{n} fuel model row(s), and a model-0 row for the rest"),
            (n, false) => format!("{n} fuel model row(s), no model-0 row"),
        },
        (None, Some(p)) => p.display().to_string(),
        _ => "-".into(),
    };
    println!("  moistures: {moisture}");
    let weather = match (&f.weather, &f.weather_file, f.wind) {
        (Some(w), _, _) => format!("{} period(s) of RAWS rows", w.periods.len()),
        (None, Some(p), _) => p.display().to_string(),
        (None, None, Some((s, d))) => format!("{s:.2} m/s (20 ft) from {d}°"),
        _ => "-".into(),
    };
    println!(
        "  weather: {weather}{}",
        f.atm_file.as_ref().map_or(String::new(), |p| format!("; wind grids {}", p.display()))
    );
    let hourly = f.weather.is_some()
        || f.weather_file.as_ref().is_some_and(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("wxs") || e.eq_ignore_ascii_case("raws"))
        });
    if hourly || f.daily_weather_file.is_some() {
        println!("  dead-fuel moistures: conditioned through the stream's temperature, humidity, cloud and rain (as FARSITE; `spread --dead-moisture fixed` holds them)");
    }
    // FlamMap's conditioning period and the fire's one wind beside the stream
    let at = |t: Option<(u32, u32, u32, u32)>| t.map(|(mo, d, h, mi)| format!("{mo:02}-{d:02} {h:02}:{mi:02}"));
    if let Some(end) = at(f.conditioning_end) {
        let start = at(f.conditioning_start).unwrap_or_else(|| "the first record".into());
        let wind = f.wind.map_or(String::new(), |(s, d)| format!(", with {s:.2} m/s (20 ft) from {d}° for the fire"));
        println!(
            "  conditioning period (FlamMap's): {start} to {end}{wind}: `behave --landscape` takes it; `spread`, `forecast` and `monitor` condition through the whole run"
        );
    }
    if !f.custom_fuels.is_empty() {
        let codes: Vec<String> = f.custom_fuels.iter().map(|m| format!("{} {}", m.number, m.code)).collect();
        println!("  custom fuel models: {}", codes.join(", "));
    }
    if let Some(b) = &f.burn_periods_min {
        println!("  burn periods: {} window(s)", b.len());
    }
    for n in &f.notices {
        println!("  notice: {n}");
    }
    Ok(())
}
