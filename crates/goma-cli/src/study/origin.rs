//! Which hosts and origins the study answers (see `docs/study.md`): a request's `Host` must be the
//! address the server listens on (for an unspecified one, `0.0.0.0`, any IP address with its
//! port), a name the design allows (`allowed_hosts`, e.g. `localhost`), or the host of its
//! `public_origin`; a POST's `Origin`, when it has one, must be `http://` one of those hosts or
//! exactly the public origin. A page a browser loaded from any other name — a name rebound to this
//! machine by its DNS — is refused before any handler reads it.

use std::net::{IpAddr, SocketAddr};

use anyhow::{bail, Result};

/// The most names `allowed_hosts` may list.
const MAX_HOSTS: usize = 100;

/// What the server answers to.
#[derive(Debug, Clone)]
pub struct Origins {
    listening: SocketAddr,
    /// `allowed_hosts`, lower case: `name` (any port) or `name:port`.
    names: Vec<String>,
    /// `public_origin`, without a trailing `/`.
    public: Option<String>,
}

impl Origins {
    /// The hosts of a server listening on `listening`, with the design's `allowed_hosts` and
    /// `public_origin` (each checked: an error names the bad one).
    pub fn new(listening: SocketAddr, allowed_hosts: &[String], public_origin: Option<&str>) -> Result<Origins> {
        if allowed_hosts.len() > MAX_HOSTS {
            bail!("allowed_hosts lists at most {MAX_HOSTS} names");
        }
        let names = allowed_hosts.iter().map(|h| checked_host(h)).collect::<Result<_>>()?;
        let public = public_origin.map(checked_origin).transpose()?;
        Ok(Origins { listening, names, public })
    }

    /// Where the participants' links point: the public origin, else `http://` the listening
    /// address.
    pub fn base(&self) -> String {
        self.public.clone().unwrap_or_else(|| format!("http://{}", self.listening))
    }

    /// Whether a request with `Host: host` is one for this server.
    pub fn host_allowed(&self, host: &str) -> bool {
        let host = host.to_ascii_lowercase();
        self.listening_or_named(&host)
            || self.public.as_deref().and_then(|o| o.split_once("://")).is_some_and(|(_, a)| a == host)
    }

    /// Whether `host` (lower case) is the listening address or an `allowed_hosts` entry.
    fn listening_or_named(&self, host: &str) -> bool {
        let Some((name, port)) = split_host(host) else { return false };
        if self.names.iter().any(|n| n == host || n == name) {
            return true;
        }
        if port != Some(self.listening.port()) {
            return false;
        }
        let ip = self.listening.ip();
        let given = name.trim_start_matches('[').trim_end_matches(']').parse::<IpAddr>();
        given.is_ok_and(|given| given == ip || ip.is_unspecified())
    }

    /// Whether a POST from a page of `origin` may act: exactly the public origin, or `http://`
    /// the listening address or an allowed host.
    pub fn origin_allowed(&self, origin: &str) -> bool {
        if self.public.as_deref().is_some_and(|p| p.eq_ignore_ascii_case(origin)) {
            return true;
        }
        let authority = origin.strip_prefix("http://").filter(|a| !a.contains('/'));
        authority.is_some_and(|a| self.listening_or_named(&a.to_ascii_lowercase()))
    }
}

/// `name[:port]` (or `[v6][:port]`) as its name and port; `None` when the port is not a number.
fn split_host(host: &str) -> Option<(&str, Option<u16>)> {
    let colon = if host.starts_with('[') { host.rfind("]:").map(|i| i + 1) } else { host.rfind(':') };
    match colon {
        Some(i) => Some((&host[..i], Some(host[i + 1..].parse().ok()?))),
        None => Some((host, None)),
    }
}

/// An `allowed_hosts` entry: a DNS name or address, optionally with `:port`, lower-cased.
fn checked_host(entry: &str) -> Result<String> {
    let lower = entry.to_ascii_lowercase();
    let ok_chars = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"-.[]:".contains(&b));
    match split_host(&lower) {
        Some((name, _)) if ok_chars(name) && name.len() <= 253 => Ok(lower),
        _ => bail!("allowed_hosts: {entry:?} is not a host name (like \"study.example.org\" or \"study.local:8080\")"),
    }
}

/// `public_origin`: `http://` or `https://` and a host, nothing after it.
fn checked_origin(origin: &str) -> Result<String> {
    let trimmed = origin.trim_end_matches('/');
    let authority = trimmed.strip_prefix("https://").or_else(|| trimmed.strip_prefix("http://"));
    match authority {
        Some(a) if !a.contains('/') && checked_host(a).is_ok() => Ok(trimmed.to_ascii_lowercase()),
        _ => bail!("public_origin: {origin:?} is not an origin (like \"https://study.example.org\", no path)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loopback() -> Origins {
        Origins::new("127.0.0.1:8080".parse().expect("an address"), &[], None).expect("origins")
    }

    #[test]
    fn only_the_listening_address_is_the_host_of_a_loopback_server() {
        let o = loopback();
        assert!(o.host_allowed("127.0.0.1:8080"));
        for bad in ["rebound.example:8080", "127.0.0.1:8081", "127.0.0.1", "10.0.0.1:8080", "localhost:8080", ""] {
            assert!(!o.host_allowed(bad), "{bad}");
        }
        assert!(o.origin_allowed("http://127.0.0.1:8080"));
        let bad_origins = ["http://localhost:8080", "http://rebound.example:8080", "https://127.0.0.1:8080", "null"];
        for bad in bad_origins.into_iter().chain(["http://127.0.0.1:8080/x"]) {
            assert!(!o.origin_allowed(bad), "{bad}");
        }
    }

    #[test]
    fn allowed_names_and_the_public_origin_are_accepted_exactly() {
        let hosts = vec!["study.local".to_string(), "lab.example:9000".to_string(), "LocalHost".to_string()];
        let addr = "0.0.0.0:8080".parse().expect("an address");
        let o = Origins::new(addr, &hosts, Some("https://Study.Example.org/")).expect("origins");
        assert!(
            o.host_allowed("study.local:8080")
                && o.host_allowed("lab.example:9000")
                && o.host_allowed("localhost:8080")
        );
        assert!(o.host_allowed("study.example.org") && o.host_allowed("192.168.1.5:8080"));
        assert!(!o.host_allowed("lab.example:9001") && !o.host_allowed("evil.example:8080"));
        assert!(o.origin_allowed("https://study.example.org") && !o.origin_allowed("https://study.local:8080"));
        assert!(!o.origin_allowed("http://study.example.org") && o.origin_allowed("http://study.local:8080"));
        assert_eq!(o.base(), "https://study.example.org");
        let err = Origins::new(addr, &[], Some("https://x.org/path")).expect_err("a path");
        assert!(err.to_string().contains("public_origin"), "{err}");
        let err = Origins::new(addr, &["a b".into()], None).expect_err("a space");
        assert!(err.to_string().contains("allowed_hosts"), "{err}");
    }
}
