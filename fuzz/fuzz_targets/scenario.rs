//! Scenario TOML into `Scenario::from_toml_str` and its base command: a scenario or a typed
//! error for every input (the commands are not generated: that is the generator's run time,
//! not the parser's).
#![no_main]

use gait_core::scenario::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scenario) = Scenario::from_toml_str(text) {
        let _ = scenario.base_command();
    }
});
