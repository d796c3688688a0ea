//! Prints a DDS file's header as ddsfile reads it, and its texels' bit patterns, as one JSON object.

use std::fs::File;

fn main() {
    let path = std::env::args().nth(1).expect("usage: dds_reader FILE.dds");
    let dds = ddsfile::Dds::read(File::open(&path).expect("cannot open the file")).expect("not a DDS file");
    let header10 = dds.header10.as_ref().expect("no DX10 header");
    let data = dds.get_data(0).expect("no texel data");
    let bits: Vec<String> = data
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]).to_string())
        .collect();
    println!(
        "{{\"format\": \"{:?}\", \"dimension\": \"{:?}\", \"width\": {}, \"height\": {}, \"depth\": {}, \
         \"mip_levels\": {}, \"array_layers\": {}, \"volume\": {}, \"pitch\": {}, \"bits\": [{}]}}",
        dds.get_dxgi_format().expect("no DXGI format"),
        header10.resource_dimension,
        dds.get_width(),
        dds.get_height(),
        dds.get_depth(),
        dds.get_num_mipmap_levels(),
        dds.get_num_array_layers(),
        dds.header.caps2.contains(ddsfile::Caps2::VOLUME),
        dds.get_pitch().unwrap_or(0),
        bits.join(", ")
    );
}
