//! Single-band GeoTIFF rasters on a landscape's grid (arrival time, rate of spread, ...): the
//! `tiff` crate's encoder plus the GeoTIFF tags: ModelPixelScale (33550), ModelTiepoint (33922,
//! the north-west corner of cell (0, 0), PixelIsArea), the CRS's GeoKeys (34735–34737) and
//! GDAL_NODATA (42113). Without a CRS the file still carries its grid, in the landscape's own
//! coordinates, and no GeoKeys.

use crate::crs::Crs;
use crate::landscape::LandscapeGrid;
use std::io::Cursor;
use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::{TiffEncoder, TiffValue};
use tiff::tags::Tag;

/// f32 GeoTIFF bytes of `values_row0_north` (row-major, row 0 the northern row), with `nodata`
/// named in GDAL_NODATA (NaN allowed).
///
/// # Panics
/// When `values_row0_north` does not hold `grid.ncols × grid.nrows` values or the grid is
/// empty: a caller's bug, not an input error ([`try_geotiff_f32`] returns it instead).
pub fn geotiff_f32(grid: &LandscapeGrid, values_row0_north: &[f32], nodata: f32, crs: Option<&Crs>) -> Vec<u8> {
    try_geotiff_f32(grid, values_row0_north, nodata, crs).expect("geotiff_f32: values must fill the grid")
}

/// [`geotiff_f32`] returning a size mismatch as an error.
pub fn try_geotiff_f32(
    grid: &LandscapeGrid,
    values_row0_north: &[f32],
    nodata: f32,
    crs: Option<&Crs>,
) -> Result<Vec<u8>, String> {
    encode::<colortype::Gray32Float>(grid, values_row0_north, &nodata_text(nodata as f64), crs)
}

/// u8 GeoTIFF (classes such as crown fire activity 0–3); `nodata` `None` for none.
pub fn try_geotiff_u8(
    grid: &LandscapeGrid,
    values_row0_north: &[u8],
    nodata: Option<u8>,
    crs: Option<&Crs>,
) -> Result<Vec<u8>, String> {
    encode::<colortype::Gray8>(grid, values_row0_north, &nodata.map(|v| v.to_string()).unwrap_or_default(), crs)
}

/// i16 GeoTIFF (fuel codes, elevation in metres).
pub fn try_geotiff_i16(
    grid: &LandscapeGrid,
    values_row0_north: &[i16],
    nodata: i16,
    crs: Option<&Crs>,
) -> Result<Vec<u8>, String> {
    encode::<colortype::GrayI16>(grid, values_row0_north, &nodata.to_string(), crs)
}

fn nodata_text(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        // GDAL parses the tag with strtod: Rust's shortest form reads back exactly.
        format!("{v}")
    }
}

fn encode<C: ColorType>(
    grid: &LandscapeGrid,
    values: &[C::Inner],
    nodata: &str,
    crs: Option<&Crs>,
) -> Result<Vec<u8>, String>
where
    [C::Inner]: TiffValue,
{
    let (w, h) = (u32::try_from(grid.ncols), u32::try_from(grid.nrows));
    let (Ok(w), Ok(h)) = (w, h) else {
        return Err(format!("grid {}×{} is too large for a TIFF", grid.ncols, grid.nrows));
    };
    if w == 0 || h == 0 {
        return Err("grid has no cells".into());
    }
    if values.len() != grid.len() {
        return Err(format!("{} values for a {}×{} grid", values.len(), grid.ncols, grid.nrows));
    }
    let e = |e: tiff::TiffError| format!("GeoTIFF encoding: {e}");
    let mut buf = Cursor::new(Vec::new());
    {
        let mut enc = TiffEncoder::new(&mut buf).map_err(e)?;
        let mut img = enc.new_image::<C>(w, h).map_err(e)?;
        let d = img.encoder();
        d.write_tag(Tag::ModelPixelScaleTag, &[grid.cell_m, grid.cell_m, 0.0][..]).map_err(e)?;
        // Raster (0, 0) — the north-west corner — sits at (x_min, y_max).
        d.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, grid.x_min_m, grid.y_max_m(), 0.0][..]).map_err(e)?;
        if let Some(c) = crs {
            let k = c.to_geokeys();
            d.write_tag(Tag::GeoKeyDirectoryTag, &k.directory[..]).map_err(e)?;
            if !k.doubles.is_empty() {
                d.write_tag(Tag::GeoDoubleParamsTag, &k.doubles[..]).map_err(e)?;
            }
            if !k.ascii.is_empty() {
                d.write_tag(Tag::GeoAsciiParamsTag, k.ascii.as_str()).map_err(e)?;
            }
        }
        if !nodata.is_empty() {
            d.write_tag(Tag::GdalNodata, nodata).map_err(e)?;
        }
        img.write_data(values).map_err(e)?;
    }
    Ok(buf.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiff::decoder::{Decoder, DecodingResult};

    fn grid() -> LandscapeGrid {
        LandscapeGrid { ncols: 3, nrows: 2, x_min_m: -2_000_000.0, y_min_m: 1_500_000.0, cell_m: 30.0 }
    }

    #[test]
    fn tags_and_values_read_back() {
        let crs = Crs::from_epsg(5070).unwrap();
        let v = [1.0, 2.0, 3.0, 4.0, -9999.0, 6.5];
        let bytes = geotiff_f32(&grid(), &v, -9999.0, Some(&crs));
        let mut d = Decoder::new(Cursor::new(bytes)).unwrap();
        assert_eq!(d.dimensions().unwrap(), (3, 2));
        assert_eq!(d.get_tag_f64_vec(Tag::ModelPixelScaleTag).unwrap(), vec![30.0, 30.0, 0.0]);
        assert_eq!(
            d.get_tag_f64_vec(Tag::ModelTiepointTag).unwrap(),
            vec![0.0, 0.0, 0.0, -2_000_000.0, 1_500_060.0, 0.0]
        );
        let dir = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
        let keys = crate::crs::GeoKeys {
            directory: dir,
            doubles: d.get_tag_f64_vec(Tag::GeoDoubleParamsTag).unwrap_or_default(),
            ascii: d.get_tag_ascii_string(Tag::GeoAsciiParamsTag).unwrap_or_default(),
        };
        assert_eq!(Crs::from_geokeys(&keys).unwrap().epsg(), Some(5070));
        assert_eq!(d.get_tag_ascii_string(Tag::GdalNodata).unwrap(), "-9999");
        match d.read_image().unwrap() {
            DecodingResult::F32(r) => assert_eq!(r, v),
            other => panic!("not f32: {other:?}"),
        }
    }

    #[test]
    fn user_defined_crs_round_trips_through_the_file() {
        let crs = Crs::local_plane(35.0, 33.0).unwrap();
        let bytes = try_geotiff_u8(&grid(), &[0, 1, 2, 3, 0, 1], Some(0), Some(&crs)).unwrap();
        let mut d = Decoder::new(Cursor::new(bytes)).unwrap();
        let keys = crate::crs::GeoKeys {
            directory: d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap(),
            doubles: d.get_tag_f64_vec(Tag::GeoDoubleParamsTag).unwrap(),
            ascii: d.get_tag_ascii_string(Tag::GeoAsciiParamsTag).unwrap(),
        };
        let back = Crs::from_geokeys(&keys).unwrap();
        assert_eq!(back.proj4(), crs.proj4());
        assert!(matches!(d.read_image().unwrap(), DecodingResult::U8(r) if r == [0, 1, 2, 3, 0, 1]));
    }

    #[test]
    fn no_crs_means_no_geokeys_and_wrong_sizes_are_errors() {
        let bytes = try_geotiff_i16(&grid(), &[1, 2, 3, 4, 5, 6], -1, None).unwrap();
        let mut d = Decoder::new(Cursor::new(bytes)).unwrap();
        assert!(d.find_tag(Tag::GeoKeyDirectoryTag).unwrap().is_none());
        assert!(d.find_tag(Tag::ModelTiepointTag).unwrap().is_some());
        assert!(try_geotiff_f32(&grid(), &[1.0], 0.0, None).unwrap_err().contains("1 values for a 3×2 grid"));
        let empty = LandscapeGrid { ncols: 0, ..grid() };
        assert!(try_geotiff_f32(&empty, &[], 0.0, None).is_err());
    }
}
