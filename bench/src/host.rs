//! A minimal FMI 2.0 host: unzip the `.fmu`, `dlopen` its binary, resolve
//! the `fmi2*` symbols and drive one instance, the way a simulation master
//! does (own C callbacks, no importer crate in between): Co-Simulation
//! steps, and Model Exchange right-hand sides (SetTime, SetContinuousStates,
//! GetDerivatives) where the FMU offers it.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use libloading::Library;

use crate::md::{self, ModelDescription};
use crate::Stepper;

type Component = *mut c_void;
/// The logger is variadic in the standard; a non-variadic callee is called
/// correctly through it on the C ABIs we run on (it ignores the varargs).
type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char);

#[repr(C)]
struct Callbacks {
    logger: Option<Logger>,
    allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_uint)>,
    environment: *mut c_void,
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn log_message(_env: *mut c_void, name: *const c_char, status: c_uint, category: *const c_char, message: *const c_char) {
    // SAFETY: the FMU passes NUL-terminated strings or NULL (FMI 2.0 §2.1.5).
    let text = |p: *const c_char| if p.is_null() { "?".into() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy() };
    eprintln!("[{} status {status} {}] {}", text(name), text(category), text(message));
}

static CALLBACKS: Callbacks = Callbacks {
    logger: Some(log_message),
    allocate: Some(calloc),
    free: Some(free),
    step_finished: None,
    environment: std::ptr::null_mut(),
};
// SAFETY: the table is immutable and its pointers are functions or NULL.
unsafe impl Sync for Callbacks {}

/// The fmi2* functions the inner loop and its set-up need.
struct Api {
    instantiate: unsafe extern "C" fn(*const c_char, c_uint, *const c_char, *const c_char, *const Callbacks, c_int, c_int) -> Component,
    setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_uint,
    enter_initialization_mode: unsafe extern "C" fn(Component) -> c_uint,
    exit_initialization_mode: unsafe extern "C" fn(Component) -> c_uint,
    set_real: unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> c_uint,
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_uint,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_uint,
    terminate: unsafe extern "C" fn(Component) -> c_uint,
    free_instance: unsafe extern "C" fn(Component),
    /// None for an FMU without Model Exchange (the PythonFMU peer).
    me: Option<MeApi>,
}

/// fmi2NewDiscreteStates' event info (fmi2FunctionTypes.h).
#[repr(C)]
#[derive(Default)]
struct EventInfo {
    new_discrete_states_needed: c_int,
    terminate_simulation: c_int,
    nominals_changed: c_int,
    values_changed: c_int,
    next_event_time_defined: c_int,
    next_event_time: f64,
}

/// The Model Exchange calls of a right-hand side and of its set-up.
struct MeApi {
    new_discrete_states: unsafe extern "C" fn(Component, *mut EventInfo) -> c_uint,
    enter_continuous_time_mode: unsafe extern "C" fn(Component) -> c_uint,
    set_time: unsafe extern "C" fn(Component, f64) -> c_uint,
    set_continuous_states: unsafe extern "C" fn(Component, *const f64, usize) -> c_uint,
    get_derivatives: unsafe extern "C" fn(Component, *mut f64, usize) -> c_uint,
}

/// One unpacked, loaded FMU.
pub struct Fmu {
    pub md: ModelDescription,
    pub path: PathBuf,
    api: Api,
    dir: PathBuf,
    _lib: Library,
}

/// A PythonFMU binary (pythonfmu 0.7) does not link libpython; a C host must
/// make its symbols global before loading it. Loaded once, never closed.
fn preload_python() -> Result<(), String> {
    use libloading::os::unix::{Library as UnixLibrary, RTLD_GLOBAL, RTLD_NOW};
    static LOADED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    LOADED
        .get_or_init(|| {
            let name = std::env::var("EHSA_LIBPYTHON").unwrap_or_else(|_| "libpython3.11.so.1.0".into());
            // SAFETY: loading libpython runs no code the host depends on.
            let lib = unsafe { UnixLibrary::open(Some(&name), RTLD_NOW | RTLD_GLOBAL) }.map_err(|e| format!("preloading {name}: {e}"))?;
            std::mem::forget(lib);
            Ok(())
        })
        .clone()
}

pub fn unzip(path: &Path, dir: &Path) -> Result<(), String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    archive.extract(dir).map_err(|e| format!("unzipping {}: {e}", path.display()))
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Fmu, String> {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = std::env::temp_dir().join(format!("ehsa-bench-{}-{stem}", std::process::id()));
        unzip(path, &dir)?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).map_err(|e| format!("modelDescription.xml: {e}"))?;
        let md = md::parse(&xml)?;
        if md.generation_tool.starts_with("PythonFMU") {
            preload_python()?;
        }
        let binary = dir.join("binaries/linux64").join(format!("{}.so", md.model_identifier));
        // SAFETY: loading an FMU binary is what a host does; its initialisers are trusted like its code.
        let lib = unsafe { Library::new(&binary) }.map_err(|e| format!("{}: {e}", binary.display()))?;
        let api = resolve(&lib)?;
        Ok(Fmu { md, path: path.to_path_buf(), api, dir, _lib: lib })
    }

    /// A new instance of `fmu_type` (0 Model Exchange, 1 Co-Simulation),
    /// its `parameters` (name, value) set, initialised at t = 0 (Model
    /// Exchange: in event mode).
    fn initialized(&self, fmu_type: c_uint, parameters: &[(&str, f64)]) -> Result<Component, String> {
        let (name, guid) = (CString::new("bench").unwrap(), CString::new(self.md.guid.clone()).unwrap());
        let resources = CString::new(format!("file://{}", self.dir.join("resources").display())).unwrap();
        let api = &self.api;
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let c = unsafe { (api.instantiate)(name.as_ptr(), fmu_type, guid.as_ptr(), resources.as_ptr(), &CALLBACKS, 0, 0) };
        if c.is_null() {
            return Err(format!("fmi2Instantiate of {} failed", self.md.model_identifier));
        }
        // SAFETY: c is a live instance of this library; each array holds one element.
        unsafe {
            for &(name, value) in parameters {
                check((api.set_real)(c, &self.vr(name)?, 1, &value), "fmi2SetReal of a parameter")?;
            }
            check((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment")?;
            check((api.enter_initialization_mode)(c), "fmi2EnterInitializationMode")?;
            check((api.exit_initialization_mode)(c), "fmi2ExitInitializationMode")?;
        }
        Ok(c)
    }

    pub fn vr(&self, name: &str) -> Result<c_uint, String> {
        self.md.value_refs.get(name).copied().ok_or(format!("{} has no variable {name}", self.md.model_identifier))
    }

    /// A new instance, initialised at t = 0, ready for the inner loop.
    pub fn instance(&self) -> Result<Instance<'_>, String> {
        self.instance_with(&[])
    }

    /// [`Fmu::instance`] with `parameters` (name, value) set before initialisation.
    pub fn instance_with(&self, parameters: &[(&str, f64)]) -> Result<Instance<'_>, String> {
        let (inputs, outputs) = ([self.vr("v")?, self.vr("R_load")?], [self.vr("F")?, self.vr("P_elec")?]);
        Ok(Instance { fmu: self, c: self.initialized(1, parameters)?, steps: 0, inputs, outputs })
    }

    /// The continuous states after each Co-Simulation step of `h` [s] with
    /// the input `drive` at `u[k]` over step k: the path a host's
    /// integrator follows through the same inputs.
    pub fn states_along(&self, drive: c_uint, u: &[f64], h: f64) -> Result<Vec<Vec<f64>>, String> {
        let (api, states) = (&self.api, &self.md.states);
        let c = self.initialized(1, &[])?;
        let mut path = Vec::with_capacity(u.len());
        for (k, &uk) in u.iter().enumerate() {
            let mut x = vec![0.0; states.len()];
            // SAFETY: c is live; each array holds as many elements as passed.
            let status = unsafe {
                (api.set_real)(c, &drive, 1, &uk)
                    | (api.do_step)(c, k as f64 * h, h, 1)
                    | (api.get_real)(c, states.as_ptr(), x.len(), x.as_mut_ptr())
            };
            if status > 1 {
                path.clear();
                break;
            }
            path.push(x);
        }
        // SAFETY: c is live and freed exactly once, here.
        unsafe {
            (api.terminate)(c);
            (api.free_instance)(c);
        }
        if path.len() == u.len() {
            Ok(path)
        } else {
            Err(format!("{}: a step of the path failed", self.md.model_identifier))
        }
    }

    /// A Model Exchange instance in continuous-time mode, after the event
    /// iteration at t = 0.
    pub fn me_instance(&self) -> Result<MeInstance<'_>, String> {
        let me = self.api.me.as_ref().ok_or(format!("{} has no Model Exchange", self.md.model_identifier))?;
        let c = self.initialized(0, &[])?;
        let inst = MeInstance { fmu: self, me, c };
        let mut info = EventInfo { new_discrete_states_needed: 1, ..Default::default() };
        while info.new_discrete_states_needed != 0 {
            // SAFETY: c is live; info is a local.
            check(unsafe { (me.new_discrete_states)(c, &mut info) }, "fmi2NewDiscreteStates")?;
        }
        // SAFETY: c is live.
        check(unsafe { (me.enter_continuous_time_mode)(c) }, "fmi2EnterContinuousTimeMode")?;
        Ok(inst)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

pub fn check(status: c_uint, call: &str) -> Result<(), String> {
    if status <= 1 {
        Ok(())
    } else {
        Err(format!("{call} returned status {status}"))
    }
}

fn resolve(lib: &Library) -> Result<Api, String> {
    macro_rules! sym {
        ($name:literal) => {
            // SAFETY: the symbol has the signature of the FMI 2.0 header and
            // the pointer is used only while the library is loaded.
            *unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e| format!("{}: {e}", $name))?
        };
    }
    Ok(Api {
        instantiate: sym!("fmi2Instantiate"),
        setup_experiment: sym!("fmi2SetupExperiment"),
        enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
        exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
        set_real: sym!("fmi2SetReal"),
        get_real: sym!("fmi2GetReal"),
        do_step: sym!("fmi2DoStep"),
        terminate: sym!("fmi2Terminate"),
        free_instance: sym!("fmi2FreeInstance"),
        me: resolve_me(lib).ok(),
    })
}

fn resolve_me(lib: &Library) -> Result<MeApi, libloading::Error> {
    // SAFETY: each symbol has the signature of the FMI 2.0 header and the
    // pointer is used only while the library is loaded.
    unsafe {
        Ok(MeApi {
            new_discrete_states: *lib.get(b"fmi2NewDiscreteStates\0")?,
            enter_continuous_time_mode: *lib.get(b"fmi2EnterContinuousTimeMode\0")?,
            set_time: *lib.get(b"fmi2SetTime\0")?,
            set_continuous_states: *lib.get(b"fmi2SetContinuousStates\0")?,
            get_derivatives: *lib.get(b"fmi2GetDerivatives\0")?,
        })
    }
}

/// A Model Exchange instance in continuous-time mode.
pub struct MeInstance<'a> {
    fmu: &'a Fmu,
    me: &'a MeApi,
    c: Component,
}

impl MeInstance<'_> {
    /// One right-hand side as an integrator asks for it: the drive input
    /// `u` (value reference `drive`), SetTime(t), SetContinuousStates(x),
    /// GetDerivatives into `dx`.
    pub fn rhs(&mut self, drive: c_uint, u: f64, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), String> {
        // SAFETY: c is live; each array holds as many elements as passed.
        let status = unsafe {
            (self.fmu.api.set_real)(self.c, &drive, 1, &u)
                | (self.me.set_time)(self.c, t)
                | (self.me.set_continuous_states)(self.c, x.as_ptr(), x.len())
                | (self.me.get_derivatives)(self.c, dx.as_mut_ptr(), dx.len())
        };
        if status > 1 {
            return Err(format!("{}: a right-hand side at t = {t} failed (status bits {status})", self.fmu.md.model_identifier));
        }
        Ok(())
    }
}

impl Drop for MeInstance<'_> {
    fn drop(&mut self) {
        // SAFETY: c is live and freed exactly once, here.
        unsafe {
            (self.fmu.api.terminate)(self.c);
            (self.fmu.api.free_instance)(self.c);
        }
    }
}

pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: Component,
    /// Steps done so far (the communication point is steps·h).
    steps: u64,
    inputs: [c_uint; 2],
    outputs: [c_uint; 2],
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
    /// The co-simulation inner loop: SetReal(v, R_load), DoStep(h), GetReal(F, P_elec).
    fn steps(&mut self, inputs: &[[f64; 2]], h: f64, out: &mut [f64; 2]) -> Result<(), String> {
        let api = &self.fmu.api;
        for values in inputs {
            // SAFETY: c is live; the arrays hold as many elements as passed.
            let status = unsafe {
                (api.set_real)(self.c, self.inputs.as_ptr(), 2, values.as_ptr())
                    | (api.do_step)(self.c, self.steps as f64 * h, h, 1)
                    | (api.get_real)(self.c, self.outputs.as_ptr(), 2, out.as_mut_ptr())
            };
            self.steps += 1;
            if status > 1 {
                return Err(format!("{}: a call of step {} failed (status bits {status})", self.fmu.md.model_identifier, self.steps));
            }
        }
        Ok(())
    }
}
