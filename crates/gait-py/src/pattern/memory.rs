//! The memory of a `gait.Pattern`: its core pattern shared with the numpy views made of it
//! (cached, one per array), taken by a call that generates into it (`out=`) and given back,
//! copy-on-write when a view still holds the old buffers.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use gait_core::generator::Pattern as CorePattern;
use pyo3::prelude::*;

use super::Pattern;
use crate::errors::error;
use crate::robot::Robot;

/// What a `gait.Pattern` holds: its core pattern, or nothing while a call generates into it.
pub(super) enum Contents {
    /// A whole pattern (empty, from `Generator.new_pattern`), with its numpy arrays once
    /// made (in [`super::FIELDS`] order).
    Ready {
        core: Arc<CorePattern>,
        arrays: Arrays,
    },
    /// Taken by a call generating into it (`out=`), which runs with the GIL released.
    Busy,
    /// The last call generating into it failed: the buffers are kept for the next `out=`,
    /// the contents are not a pattern.
    Failed(Arc<CorePattern>),
}

/// The numpy arrays of one contents, made on first access, so that `p.q is p.q`.
pub(super) type Arrays = [Option<Py<PyAny>>; super::FIELDS];

impl Pattern {
    /// Wraps `inner` (no copy).
    pub fn new(_py: Python<'_>, inner: CorePattern, robot: Py<Robot>) -> PyResult<Self> {
        Ok(Pattern {
            contents: Mutex::new(Contents::Ready {
                core: Arc::new(inner),
                arrays: Arrays::default(),
            }),
            robot,
        })
    }

    pub(super) fn lock(&self) -> MutexGuard<'_, Contents> {
        // A panic while the lock is held (a bug) leaves a valid state: take it as it is.
        self.contents.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The core pattern, shared; `context` names the caller and argument in the errors for a
    /// pattern being generated into or whose last generation failed.
    pub fn core(&self, context: &str) -> PyResult<Arc<CorePattern>> {
        self.core_as("GaitError", context)
    }

    /// [`Pattern::core`] for a pattern passed as an argument: the errors are
    /// `ParameterError`s.
    pub fn argument(&self, context: &str) -> PyResult<Arc<CorePattern>> {
        self.core_as("ParameterError", context)
    }

    fn core_as(&self, class: &str, context: &str) -> PyResult<Arc<CorePattern>> {
        match &*self.lock() {
            Contents::Ready { core, .. } => Ok(Arc::clone(core)),
            Contents::Busy => Err(busy(class, context)),
            Contents::Failed(_) => Err(failed(class, context)),
        }
    }

    /// The array `index` of [`super::FIELDS`]: the one made before for these contents, or `make`'s
    /// (made without the lock held, since numpy may run Python code; kept if the contents
    /// are still those it was made of).
    pub(super) fn cached<'py>(
        &self,
        py: Python<'py>,
        index: usize,
        context: &str,
        make: impl FnOnce(&Arc<CorePattern>) -> PyResult<Bound<'py, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let core = match &*self.lock() {
            Contents::Ready { arrays, core } => match arrays.get(index) {
                Some(Some(array)) => return Ok(array.clone_ref(py)),
                _ => Arc::clone(core),
            },
            Contents::Busy => return Err(busy("GaitError", context)),
            Contents::Failed(_) => return Err(failed("GaitError", context)),
        };
        let array = make(&core)?.unbind();
        if let Contents::Ready { core: now, arrays } = &mut *self.lock() {
            if let Some(slot @ None) = arrays.get_mut(index) {
                if Arc::ptr_eq(now, &core) {
                    *slot = Some(array.clone_ref(py));
                }
            }
        }
        Ok(array)
    }

    /// Takes the buffers for a call generating into the pattern (`out=`), after `check` on
    /// them; the pattern is busy until [`Pattern::put`].
    pub fn take(
        &self,
        context: &str,
        check: impl FnOnce(&CorePattern) -> PyResult<()>,
    ) -> PyResult<Arc<CorePattern>> {
        let mut guard = self.lock();
        let core = match &*guard {
            Contents::Ready { core, .. } | Contents::Failed(core) => core,
            Contents::Busy => return Err(busy("ParameterError", context)),
        };
        check(core)?;
        let old = std::mem::replace(&mut *guard, Contents::Busy);
        drop(guard);
        // The arrays made (Python objects) are dropped without the lock held, since a
        // finaliser may run Python code that reads this pattern. Those only this pattern
        // held die, giving back their share of the buffers; a view someone still holds keeps
        // its share, so that `writable` gives the pattern fresh buffers.
        match old {
            Contents::Ready { core, .. } | Contents::Failed(core) => Ok(core),
            Contents::Busy => Err(busy("ParameterError", context)),
        }
    }

    /// Gives back the buffers [`Pattern::take`] took, whole if `ok`.
    pub fn put(&self, core: Arc<CorePattern>, ok: bool) {
        *self.lock() = if ok {
            Contents::Ready {
                core,
                arrays: Arrays::default(),
            }
        } else {
            Contents::Failed(core)
        };
    }
}

fn busy(class: &str, context: &str) -> PyErr {
    error(
        class,
        format!(
            "{context}: the pattern is being generated into (out=) by a call that has not \
             returned"
        ),
    )
}

fn failed(class: &str, context: &str) -> PyErr {
    error(
        class,
        format!(
            "{context}: the last call that generated into this pattern (out=) failed, so it \
             holds no pattern; generate into it again or use another"
        ),
    )
}
