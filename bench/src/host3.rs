//! The FMI 3.0 twin of [`crate::host`]'s Co-Simulation loop: unzip the
//! FMI 3.0 `.fmu`, `dlopen` its binary, resolve the `fmi3*` symbols and step
//! one instance with `fmi3SetFloat64(v, R_load)`, `fmi3DoStep(h)`,
//! `fmi3GetFloat64(F, P_elec)`.

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use libloading::Library;

use crate::host::{check, unzip};
use crate::md::{self, ModelDescription};
use crate::Stepper;

type Instance3 = *mut c_void;
type Status = i32;
type Logger = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

unsafe extern "C" fn log_message(_env: *mut c_void, status: Status, category: *const c_char, message: *const c_char) {
    // SAFETY: the FMU passes NUL-terminated strings or NULL (FMI 3.0 §2.3.1).
    let text = |p: *const c_char| if p.is_null() { "?".into() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy() };
    eprintln!("[status {status} {}] {}", text(category), text(message));
}

/// The fmi3* functions of the Co-Simulation loop and its set-up.
struct Api {
    #[allow(clippy::type_complexity)]
    instantiate: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const u32,
        usize,
        *mut c_void,
        Option<Logger>,
        *const c_void,
    ) -> Instance3,
    enter_initialization_mode: unsafe extern "C" fn(Instance3, bool, f64, f64, bool, f64) -> Status,
    exit_initialization_mode: unsafe extern "C" fn(Instance3) -> Status,
    set_float64: unsafe extern "C" fn(Instance3, *const u32, usize, *const f64, usize) -> Status,
    get_float64: unsafe extern "C" fn(Instance3, *const u32, usize, *mut f64, usize) -> Status,
    do_step: unsafe extern "C" fn(Instance3, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status,
    terminate: unsafe extern "C" fn(Instance3) -> Status,
    free_instance: unsafe extern "C" fn(Instance3),
}

/// One unpacked, loaded FMI 3.0 FMU.
pub struct Fmu3 {
    pub md: ModelDescription,
    api: Api,
    dir: PathBuf,
    _lib: Library,
}

impl Fmu3 {
    pub fn load(path: &Path) -> Result<Fmu3, String> {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = std::env::temp_dir().join(format!("ehsa-bench-{}-fmi3-{stem}", std::process::id()));
        unzip(path, &dir)?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).map_err(|e| format!("modelDescription.xml: {e}"))?;
        let md = md::parse3(&xml)?;
        let binary = dir.join("binaries/x86_64-linux").join(format!("{}.so", md.model_identifier));
        // SAFETY: loading an FMU binary is what a host does; its initialisers are trusted like its code.
        let lib = unsafe { Library::new(&binary) }.map_err(|e| format!("{}: {e}", binary.display()))?;
        let api = resolve(&lib)?;
        Ok(Fmu3 { md, api, dir, _lib: lib })
    }

    fn vr(&self, name: &str) -> Result<u32, String> {
        self.md.value_refs.get(name).copied().ok_or(format!("{} has no variable {name}", self.md.model_identifier))
    }

    /// A new Co-Simulation instance with `parameters` (name, value) set,
    /// initialised at t = 0, ready for the inner loop.
    pub fn instance_with(&self, parameters: &[(&str, f64)]) -> Result<Instance<'_>, String> {
        let (name, token) = (CString::new("bench").unwrap(), CString::new(self.md.guid.clone()).unwrap());
        let resources = CString::new(format!("{}/", self.dir.join("resources").display())).unwrap();
        let api = &self.api;
        // SAFETY: valid C strings and a logger that outlives the instance; no intermediate variables.
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(log_message),
                std::ptr::null(),
            )
        };
        if c.is_null() {
            return Err(format!("fmi3InstantiateCoSimulation of {} failed", self.md.model_identifier));
        }
        let instance =
            Instance { fmu: self, c, steps: 0, inputs: [self.vr("v")?, self.vr("R_load")?], outputs: [self.vr("F")?, self.vr("P_elec")?] };
        // SAFETY: c is a live instance of this library; each array holds one element.
        unsafe {
            check((api.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0) as u32, "fmi3EnterInitializationMode")?;
            for &(name, value) in parameters {
                check((api.set_float64)(c, &self.vr(name)?, 1, &value, 1) as u32, "fmi3SetFloat64 of a parameter")?;
            }
            check((api.exit_initialization_mode)(c) as u32, "fmi3ExitInitializationMode")?;
        }
        Ok(instance)
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn resolve(lib: &Library) -> Result<Api, String> {
    macro_rules! sym {
        ($name:literal) => {
            // SAFETY: the symbol has the signature of the FMI 3.0 header and
            // the pointer is used only while the library is loaded.
            *unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e| format!("{}: {e}", $name))?
        };
    }
    Ok(Api {
        instantiate: sym!("fmi3InstantiateCoSimulation"),
        enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
        exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
        set_float64: sym!("fmi3SetFloat64"),
        get_float64: sym!("fmi3GetFloat64"),
        do_step: sym!("fmi3DoStep"),
        terminate: sym!("fmi3Terminate"),
        free_instance: sym!("fmi3FreeInstance"),
    })
}

pub struct Instance<'a> {
    fmu: &'a Fmu3,
    c: Instance3,
    /// Steps done so far (the communication point is steps·h).
    steps: u64,
    inputs: [u32; 2],
    outputs: [u32; 2],
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: c is live and freed exactly once, here.
        unsafe {
            (self.fmu.api.terminate)(self.c);
            (self.fmu.api.free_instance)(self.c);
        }
    }
}

impl Stepper for Instance<'_> {
    /// The co-simulation inner loop: SetFloat64(v, R_load), DoStep(h), GetFloat64(F, P_elec).
    fn steps(&mut self, inputs: &[[f64; 2]], h: f64, out: &mut [f64; 2]) -> Result<(), String> {
        let api = &self.fmu.api;
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        for values in inputs {
            // SAFETY: c is live; the arrays hold as many elements as passed; the flags are locals.
            let status = unsafe {
                (api.set_float64)(self.c, self.inputs.as_ptr(), 2, values.as_ptr(), 2)
                    | (api.do_step)(self.c, self.steps as f64 * h, h, true, &mut event, &mut terminate, &mut early, &mut last)
                    | (api.get_float64)(self.c, self.outputs.as_ptr(), 2, out.as_mut_ptr(), 2)
            };
            self.steps += 1;
            if status > 1 {
                return Err(format!("{}: a call of step {} failed (status bits {status})", self.fmu.md.model_identifier, self.steps));
            }
        }
        Ok(())
    }
}
