//! The committed header `include/ttas.h` is what cbindgen generates from `src/lib.rs` now: the
//! test fails on any difference (CI: a stale header). `TTAS_BLESS=1` rewrites it instead.

#[test]
fn committed_header_is_up_to_date() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_src(format!("{dir}/src/lib.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen parses src/lib.rs")
        .write(&mut generated);
    let path = format!("{dir}/include/ttas.h");
    if std::env::var_os("TTAS_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "ffi/include/ttas.h is stale: regenerate it with \
         `TTAS_BLESS=1 cargo test -p ttas-ffi --test header` and commit it"
    );
}
