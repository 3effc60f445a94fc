//! Certificates made at test time: a CA and a server certificate it signs for `localhost` and
//! `127.0.0.1`, Ed25519 keys from graviola (rcgen without a crypto backend of its own).

use graviola::signing::eddsa::Ed25519SigningKey;
use rcgen::{
    BasicConstraints, CertificateParams, DnType, IsCa, Issuer, KeyUsagePurpose, SanType,
    SerialNumber,
};
use std::path::{Path, PathBuf};

struct Key {
    key: Ed25519SigningKey,
    public: Vec<u8>,
}

impl Key {
    fn new() -> Key {
        let key = Ed25519SigningKey::generate().expect("a key");
        let public = key.public_key().as_bytes().to_vec();
        Key { key, public }
    }

    fn pkcs8_pem(&self) -> String {
        let mut buf = [0u8; 128];
        let der = self.key.to_pkcs8_der(&mut buf).expect("PKCS#8");
        pem::encode(&pem::Pem::new("PRIVATE KEY", der.to_vec()))
    }
}

impl rcgen::PublicKeyData for Key {
    fn der_bytes(&self) -> &[u8] {
        &self.public
    }

    fn algorithm(&self) -> &'static rcgen::SignatureAlgorithm {
        &rcgen::PKCS_ED25519
    }
}

impl rcgen::SigningKey for Key {
    fn sign(&self, msg: &[u8]) -> Result<Vec<u8>, rcgen::Error> {
        Ok(self.key.sign(msg).to_vec())
    }
}

/// A random serial number (rcgen makes one only with a crypto backend of its own).
fn serial() -> SerialNumber {
    let mut bytes = [0u8; 16];
    graviola::random::fill(&mut bytes).expect("random bytes");
    bytes[0] &= 0x7f;
    SerialNumber::from_slice(&bytes)
}

/// The files of a test PKI.
pub(crate) struct Pki {
    /// The CA certificate clients trust.
    pub ca: PathBuf,
    /// The server's certificate and key.
    pub cert: PathBuf,
    pub key: PathBuf,
}

/// Writes a CA and a server certificate (for `localhost` and 127.0.0.1) into `dir`.
pub(crate) fn make(dir: &Path) -> Pki {
    make_with(dir, false)
}

/// [`make`], with a server certificate that expired on 2002-01-01 when `expired`.
pub(crate) fn make_with(dir: &Path, expired: bool) -> Pki {
    std::fs::create_dir_all(dir).unwrap();
    let ca_key = Key::new();
    let mut ca = CertificateParams::new(Vec::<String>::new()).unwrap();
    ca.distinguished_name
        .push(DnType::CommonName, "kbreg test CA");
    ca.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
    ca.serial_number = Some(serial());
    ca.key_usages = vec![KeyUsagePurpose::KeyCertSign, KeyUsagePurpose::CrlSign];
    let ca_cert = ca.self_signed(&ca_key).unwrap();
    let issuer = Issuer::new(ca, ca_key);
    let server_key = Key::new();
    let mut server = CertificateParams::new(vec!["localhost".to_string()]).unwrap();
    server
        .distinguished_name
        .push(DnType::CommonName, "localhost");
    server
        .subject_alt_names
        .push(SanType::IpAddress([127, 0, 0, 1].into()));
    server.serial_number = Some(serial());
    if expired {
        server.not_before = rcgen::date_time_ymd(2001, 1, 1);
        server.not_after = rcgen::date_time_ymd(2002, 1, 1);
    }
    let server_cert = server.signed_by(&server_key, &issuer).unwrap();
    let pki = Pki {
        ca: dir.join("ca.pem"),
        cert: dir.join("server.pem"),
        key: dir.join("server.key"),
    };
    std::fs::write(&pki.ca, ca_cert.pem()).unwrap();
    std::fs::write(&pki.cert, server_cert.pem()).unwrap();
    std::fs::write(&pki.key, server_key.pkcs8_pem()).unwrap();
    pki
}

/// Writes one self-signed certificate for `names` (host names or IP addresses) that says
/// `CA:TRUE`, as `openssl req -x509` makes by default, both as the server's certificate and
/// as the file clients trust (`ca` and `cert` are the same file).
pub(crate) fn self_signed(dir: &Path, names: &[&str]) -> Pki {
    std::fs::create_dir_all(dir).unwrap();
    let key = Key::new();
    let names = names.iter().map(|n| n.to_string()).collect::<Vec<_>>();
    let mut params = CertificateParams::new(names).unwrap();
    params
        .distinguished_name
        .push(DnType::CommonName, "kbreg self-signed");
    params.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
    params.serial_number = Some(serial());
    let cert = params.self_signed(&key).unwrap();
    let pki = Pki {
        ca: dir.join("server.pem"),
        cert: dir.join("server.pem"),
        key: dir.join("server.key"),
    };
    std::fs::write(&pki.cert, cert.pem()).unwrap();
    std::fs::write(&pki.key, key.pkcs8_pem()).unwrap();
    pki
}
