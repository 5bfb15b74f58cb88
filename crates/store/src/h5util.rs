//! Thin helpers over hdf5-metno: datasets with `units`/`description` attributes, string attributes,
//! typed attribute values, and reads that check shapes and name the offending object.

use crate::error::{invalid, schema, Context, Result};
use hdf5::types::{TypeDescriptor, VarLenUnicode};
use hdf5::{Dataset, Group, H5Type, Location};
use ndarray::{Array, Dimension};
use std::collections::BTreeMap;

/// A scalar attribute value (solver settings, study metadata). Written with the HDF5 type that h5py
/// maps to the natural Python type: bool -> numpy.bool_, Int -> int64, Float -> float64, Text -> str.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum AttrValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    Text(String),
}

impl From<bool> for AttrValue {
    fn from(v: bool) -> Self {
        AttrValue::Bool(v)
    }
}
impl From<i64> for AttrValue {
    fn from(v: i64) -> Self {
        AttrValue::Int(v)
    }
}
impl From<usize> for AttrValue {
    fn from(v: usize) -> Self {
        AttrValue::Int(v as i64)
    }
}
impl From<f64> for AttrValue {
    fn from(v: f64) -> Self {
        AttrValue::Float(v)
    }
}
impl From<&str> for AttrValue {
    fn from(v: &str) -> Self {
        AttrValue::Text(v.to_owned())
    }
}
impl From<String> for AttrValue {
    fn from(v: String) -> Self {
        AttrValue::Text(v)
    }
}

fn loc_name(loc: &Location) -> String {
    loc.name()
}

fn to_vlu(value: &str, what: &str) -> Result<VarLenUnicode> {
    value
        .parse::<VarLenUnicode>()
        .map_err(|e| invalid(what, format!("string cannot be stored in HDF5: {e}")))
}

/// Writes (or overwrites) a scalar UTF-8 string attribute.
pub(crate) fn set_str(loc: &Location, name: &str, value: &str) -> Result<()> {
    let where_ = || format!("writing attribute {}@{name}", loc_name(loc));
    if loc.attr(name).is_ok() {
        loc.delete_attr(name).ctx(where_)?;
    }
    let v = to_vlu(value, &format!("{}@{name}", loc_name(loc)))?;
    loc.new_attr::<VarLenUnicode>()
        .create(name)
        .ctx(where_)?
        .write_scalar(&v)
        .ctx(where_)
}

/// Writes (or overwrites) a scalar numeric/bool attribute.
pub(crate) fn set_scalar<T: H5Type>(loc: &Location, name: &str, value: T) -> Result<()> {
    let where_ = || format!("writing attribute {}@{name}", loc_name(loc));
    if loc.attr(name).is_ok() {
        loc.delete_attr(name).ctx(where_)?;
    }
    loc.new_attr::<T>()
        .create(name)
        .ctx(where_)?
        .write_scalar(&value)
        .ctx(where_)
}

/// Writes a list of strings as a 1-D variable-length string attribute (h5py reads an array of str).
pub(crate) fn set_str_list(loc: &Location, name: &str, values: &[String]) -> Result<()> {
    let where_ = || format!("writing attribute {}@{name}", loc_name(loc));
    let v = values
        .iter()
        .map(|s| to_vlu(s, &format!("{}@{name}", loc_name(loc))))
        .collect::<Result<Vec<_>>>()?;
    let arr = ndarray::Array1::from(v);
    loc.new_attr_builder()
        .with_data(&arr)
        .create(name)
        .ctx(where_)
        .map(|_| ())
}

pub(crate) fn set_f64_list(loc: &Location, name: &str, values: &[f64]) -> Result<()> {
    let where_ = || format!("writing attribute {}@{name}", loc_name(loc));
    let arr = ndarray::Array1::from(values.to_vec());
    loc.new_attr_builder()
        .with_data(&arr)
        .create(name)
        .ctx(where_)
        .map(|_| ())
}

pub(crate) fn set_attr_value(loc: &Location, name: &str, value: &AttrValue) -> Result<()> {
    match value {
        AttrValue::Bool(b) => set_scalar(loc, name, *b),
        AttrValue::Int(i) => set_scalar(loc, name, *i),
        AttrValue::Float(f) => set_scalar(loc, name, *f),
        AttrValue::Text(s) => set_str(loc, name, s),
    }
}

pub(crate) fn has_attr(loc: &Location, name: &str) -> bool {
    loc.attr(name).is_ok()
}

pub(crate) fn get_str(loc: &Location, name: &str) -> Result<String> {
    let attr = loc
        .attr(name)
        .map_err(|_| schema(loc_name(loc), format!("missing attribute '{name}'")))?;
    let d = attr
        .dtype()
        .and_then(|t| t.to_descriptor())
        .ctx(|| format!("reading attribute {}@{name}", loc_name(loc)))?;
    match d {
        TypeDescriptor::VarLenUnicode | TypeDescriptor::VarLenAscii => attr
            .read_scalar::<VarLenUnicode>()
            .map(|s| s.as_str().to_owned())
            .ctx(|| format!("reading attribute {}@{name}", loc_name(loc))),
        other => Err(schema(
            format!("{}@{name}", loc_name(loc)),
            format!("expected a string attribute, found {other}"),
        )),
    }
}

pub(crate) fn get_scalar<T: H5Type>(loc: &Location, name: &str) -> Result<T> {
    let attr = loc
        .attr(name)
        .map_err(|_| schema(loc_name(loc), format!("missing attribute '{name}'")))?;
    attr.read_scalar::<T>()
        .ctx(|| format!("reading attribute {}@{name}", loc_name(loc)))
}

pub(crate) fn get_str_list(loc: &Location, name: &str) -> Result<Vec<String>> {
    let attr = loc
        .attr(name)
        .map_err(|_| schema(loc_name(loc), format!("missing attribute '{name}'")))?;
    let v: Vec<VarLenUnicode> = attr
        .read_raw()
        .ctx(|| format!("reading attribute {}@{name}", loc_name(loc)))?;
    Ok(v.into_iter().map(|s| s.as_str().to_owned()).collect())
}

pub(crate) fn get_f64_list(loc: &Location, name: &str) -> Result<Vec<f64>> {
    let attr = loc
        .attr(name)
        .map_err(|_| schema(loc_name(loc), format!("missing attribute '{name}'")))?;
    attr.read_raw()
        .ctx(|| format!("reading attribute {}@{name}", loc_name(loc)))
}

/// Reads any scalar attribute as an [`AttrValue`], choosing the variant from the stored HDF5 type.
pub(crate) fn get_attr_value(loc: &Location, name: &str) -> Result<AttrValue> {
    let attr = loc
        .attr(name)
        .map_err(|_| schema(loc_name(loc), format!("missing attribute '{name}'")))?;
    let where_ = || format!("reading attribute {}@{name}", loc_name(loc));
    let d = attr.dtype().and_then(|t| t.to_descriptor()).ctx(where_)?;
    if !attr.is_scalar() {
        return Err(schema(
            format!("{}@{name}", loc_name(loc)),
            "expected a scalar attribute",
        ));
    }
    Ok(match d {
        TypeDescriptor::Boolean => AttrValue::Bool(attr.read_scalar::<bool>().ctx(where_)?),
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => {
            AttrValue::Int(attr.read_scalar::<i64>().ctx(where_)?)
        }
        TypeDescriptor::Float(_) => AttrValue::Float(attr.read_scalar::<f64>().ctx(where_)?),
        TypeDescriptor::VarLenUnicode | TypeDescriptor::VarLenAscii => AttrValue::Text(
            attr.read_scalar::<VarLenUnicode>()
                .ctx(where_)?
                .as_str()
                .to_owned(),
        ),
        other => {
            return Err(schema(
                format!("{}@{name}", loc_name(loc)),
                format!("unsupported attribute type {other}"),
            ))
        }
    })
}

/// Writes the attributes of `settings` onto `loc`, refusing names the schema reserves.
pub(crate) fn set_attr_map(
    loc: &Location,
    settings: &BTreeMap<String, AttrValue>,
    reserved: &[&str],
) -> Result<()> {
    for (k, v) in settings {
        if reserved.contains(&k.as_str()) {
            return Err(invalid(
                format!("settings.{k}"),
                format!("'{k}' is a reserved attribute name of this group"),
            ));
        }
        set_attr_value(loc, k, v)?;
    }
    Ok(())
}

/// Reads every scalar attribute of `loc` not in `reserved` into a map.
pub(crate) fn get_attr_map(
    loc: &Location,
    reserved: &[&str],
) -> Result<BTreeMap<String, AttrValue>> {
    let names = loc
        .attr_names()
        .ctx(|| format!("listing attributes of {}", loc_name(loc)))?;
    let mut map = BTreeMap::new();
    for n in names {
        if reserved.contains(&n.as_str()) {
            continue;
        }
        map.insert(n.clone(), get_attr_value(loc, &n)?);
    }
    Ok(map)
}

/// Creates a dataset holding `data`, with `units` and `description` attributes.
pub(crate) fn write_ds<T: H5Type, D: Dimension>(
    group: &Group,
    name: &str,
    data: &Array<T, D>,
    units: &str,
    description: &str,
) -> Result<Dataset> {
    let where_ = || format!("writing dataset {}/{name}", group.name());
    let ds = group
        .new_dataset_builder()
        .with_data(data)
        .create(name)
        .ctx(where_)?;
    set_str(&ds, "units", units)?;
    if !description.is_empty() {
        set_str(&ds, "description", description)?;
    }
    Ok(ds)
}

/// Reads a dataset of the given dimensionality; a missing dataset or a wrong rank is a schema error.
pub(crate) fn read_ds<T: H5Type, D: Dimension>(group: &Group, name: &str) -> Result<Array<T, D>> {
    let path = format!("{}/{name}", group.name());
    let ds = group
        .dataset(name)
        .map_err(|_| schema(&path, "missing dataset"))?;
    if let Some(nd) = D::NDIM {
        if ds.ndim() != nd {
            return Err(schema(
                &path,
                format!("expected {nd} dimensions, found shape {:?}", ds.shape()),
            ));
        }
    }
    ds.read::<T, D>().ctx(|| format!("reading dataset {path}"))
}

pub(crate) fn read_opt_ds<T: H5Type, D: Dimension>(
    group: &Group,
    name: &str,
) -> Result<Option<Array<T, D>>> {
    if group.link_exists(name) {
        read_ds(group, name).map(Some)
    } else {
        Ok(None)
    }
}

pub(crate) fn open_group(parent: &Group, name: &str) -> Result<Group> {
    parent
        .group(name)
        .map_err(|_| schema(format!("{}/{name}", parent.name()), "missing group"))
}

pub(crate) fn create_group(parent: &Group, name: &str) -> Result<Group> {
    parent
        .create_group(name)
        .ctx(|| format!("creating group {}/{name}", parent.name()))
}

/// Checks `shape == expected`, naming the field in the error.
pub(crate) fn check_shape(field: &str, shape: &[usize], expected: &[usize]) -> Result<()> {
    if shape != expected {
        return Err(invalid(
            field,
            format!("shape {shape:?} does not match the expected {expected:?}"),
        ));
    }
    Ok(())
}
