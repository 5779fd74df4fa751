//! JSON values (the CLI's reports) as Python objects.

use numpy::PyArray1;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

/// `v` as Python objects, with every list of numbers a numpy `float64` array and every list of
/// equal-length lists of numbers a 2-D array (JSON `null` inside such a list becomes NaN).
pub fn to_py_arrays<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    convert(py, v, true)
}

/// `v` as plain Python objects (lists stay lists).
pub fn to_py_plain<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    convert(py, v, false)
}

fn numbers(a: &[Value]) -> Option<Vec<f64>> {
    let mut any_number = false;
    let out = a
        .iter()
        .map(|x| match x {
            Value::Number(n) => {
                any_number = true;
                n.as_f64()
            }
            Value::Null => Some(f64::NAN),
            _ => None,
        })
        .collect::<Option<Vec<f64>>>()?;
    any_number.then_some(out)
}

fn convert<'py>(py: Python<'py>, v: &Value, arrays: bool) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            if arrays {
                if let Some(x) = numbers(a) {
                    return Ok(PyArray1::from_vec(py, x).into_any());
                }
                let rows: Option<Vec<Vec<f64>>> = a
                    .iter()
                    .map(|r| r.as_array().and_then(|r| numbers(r)))
                    .collect();
                if let Some(rows) = rows.filter(|r| !r.is_empty()) {
                    let w = rows[0].len();
                    if rows.iter().all(|r| r.len() == w) {
                        let flat: Vec<f64> = rows.into_iter().flatten().collect();
                        let n = flat.len() / w.max(1);
                        return Ok(PyArray1::from_vec(py, flat).reshape([n, w])?.into_any());
                    }
                }
            }
            let l = PyList::empty(py);
            for x in a {
                l.append(convert(py, x, arrays)?)?;
            }
            l.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, convert(py, x, arrays)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as the text of a TOML value for an override (`PATH=VALUE`).
pub fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(b) = v.cast::<pyo3::types::PyBool>() {
        return Ok(if b.is_true() { "true" } else { "false" }.into());
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(i.to_string());
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(rotorfault::sweep::spec::toml_number(x));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    Ok(v.str()?.to_string())
}
