//! Connections as both listeners accept them: how many are open at once (in all, and from one
//! peer), and when one is closed: a connection that has not sent a first request within
//! [`ConnectionLimits::first_request`], or on which no request ran for
//! [`ConnectionLimits::idle_timeout`]. Idleness is counted on *requests* ([`Activity`]), not on
//! bytes: the server's own keepalive pings, or a peer that trickles bytes, do not keep a
//! connection open.
//!
//! Without these, a thousand silent or slow clients exhaust the process' file descriptors and
//! every later request times out. When every slot is taken, a new connection first evicts
//! the oldest one that never made a request (a silent client's, most likely), so that
//! silent connections cannot lock real clients out; so does a connection from a peer that
//! has all its share open, among that peer's own. When there is none, it is accepted and
//! closed at once (it does not wait in the kernel's backlog), with a warning at most once a
//! second.

use std::collections::HashMap;
use std::future::Future;
use std::io;
use std::net::{IpAddr, SocketAddr};
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Weak};
use std::task::{Context, Poll, Waker};
use std::time::{Duration, Instant};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::Sleep;

/// The limits of one listener.
#[derive(Debug, Clone, Copy)]
pub struct ConnectionLimits {
    /// Connections open at once; more are closed as they arrive.
    pub max_connections: usize,
    /// Connections open at once from one IP address.
    pub max_per_peer: usize,
    /// A connection that has not started a request this long after it was accepted (its TLS
    /// handshake included) is closed.
    pub first_request: Duration,
    /// A connection on which no request started or ran for this long is closed.
    pub idle_timeout: Duration,
}

/// What the requests on a connection did: the listener's adapters call [`Activity::begin`]
/// for every request, and the guard it returns ends it.
#[derive(Debug)]
pub struct Activity {
    peer: IpAddr,
    accepted: Instant,
    in_flight: AtomicUsize,
    /// Milliseconds after `accepted` when the last request ended; `NEVER` before the first.
    last: AtomicU64,
    evicted: AtomicBool,
    waker: Mutex<Option<Waker>>,
}

const NEVER: u64 = u64::MAX;

impl Activity {
    fn new(peer: IpAddr) -> Arc<Activity> {
        Arc::new(Activity {
            peer,
            accepted: Instant::now(),
            in_flight: AtomicUsize::new(0),
            last: AtomicU64::new(NEVER),
            evicted: AtomicBool::new(false),
            waker: Mutex::new(None),
        })
    }

    /// A request starts: the connection is busy until the guard drops.
    pub fn begin(self: &Arc<Self>) -> InFlight {
        self.in_flight.fetch_add(1, Ordering::AcqRel);
        // a started request counts as the last one too, for the first-request rule
        self.touch();
        InFlight(Arc::clone(self))
    }

    fn touch(&self) {
        let ms = u64::try_from(self.accepted.elapsed().as_millis()).unwrap_or(NEVER - 1);
        self.last.store(ms, Ordering::Release);
    }

    fn never_used(&self) -> bool {
        self.last.load(Ordering::Acquire) == NEVER
    }

    /// When the connection is to be closed: `None` while a request runs.
    fn deadline(&self, limits: &ConnectionLimits) -> Option<Instant> {
        if self.in_flight.load(Ordering::Acquire) > 0 {
            return None;
        }
        Some(match self.last.load(Ordering::Acquire) {
            NEVER => self.accepted + limits.first_request,
            ms => self.accepted + Duration::from_millis(ms) + limits.idle_timeout,
        })
    }

    fn evict(&self) {
        self.evicted.store(true, Ordering::Release);
        if let Some(w) = kbreg_core::sync::lock(&self.waker).take() {
            w.wake();
        }
    }
}

/// A request in progress on a connection (see [`Activity::begin`]).
#[derive(Debug)]
pub struct InFlight(Arc<Activity>);

impl Drop for InFlight {
    fn drop(&mut self) {
        self.0.touch();
        self.0.in_flight.fetch_sub(1, Ordering::AcqRel);
    }
}

/// What the request handlers see of their connection (tonic's connect info, and the
/// endpoint's request extension): the peer and the connection's activity.
#[derive(Debug, Clone)]
pub struct PeerInfo {
    /// The peer's address.
    pub remote: Option<SocketAddr>,
    /// The connection's requests.
    pub activity: Arc<Activity>,
}

/// The open connections of a listener, by peer, and their activities (for eviction).
#[derive(Default)]
struct Open {
    per_peer: HashMap<IpAddr, usize>,
    activities: Vec<Weak<Activity>>,
}

/// A listener that enforces [`ConnectionLimits`].
pub struct LimitedListener {
    listener: TcpListener,
    limits: ConnectionLimits,
    slots: Arc<Semaphore>,
    open: Arc<Mutex<Open>>,
    last_warning: AtomicU64,
    started: Instant,
}

impl LimitedListener {
    /// Wraps a bound listener.
    pub fn new(listener: TcpListener, limits: ConnectionLimits) -> LimitedListener {
        LimitedListener {
            listener,
            limits,
            slots: Arc::new(Semaphore::new(limits.max_connections)),
            open: Arc::default(),
            last_warning: AtomicU64::new(0),
            started: Instant::now(),
        }
    }

    /// Its limits.
    pub fn limits(&self) -> ConnectionLimits {
        self.limits
    }

    /// The bound address.
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// The next connection within the limits (transient accept errors are logged and retried).
    pub async fn accept(&self) -> (Guarded<TcpStream>, SocketAddr) {
        loop {
            let (tcp, addr) = match self.listener.accept().await {
                Ok(accepted) => accepted,
                Err(e) => {
                    // e.g. out of file descriptors: wait for some to close
                    tracing::warn!("accept failed: {e}");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            };
            let Some(peer) = self.peer_slot_or_evict(addr.ip()).await else {
                self.warn(addr, "the peer has too many connections open");
                continue;
            };
            let Some(slot) = self.slot().await else {
                self.warn(addr, "the listener's connections are all in use");
                continue;
            };
            // small answers: without TCP_NODELAY each round trip waits for a delayed ACK
            let _ = tcp.set_nodelay(true);
            let activity = Activity::new(addr.ip());
            {
                let mut open = kbreg_core::sync::lock(&self.open);
                open.activities.retain(|a| a.strong_count() > 0);
                open.activities.push(Arc::downgrade(&activity));
            }
            return (Guarded::new(tcp, self.limits, activity, slot, peer), addr);
        }
    }

    /// A share of `ip`'s connections: a free one, else one its oldest never-used connection
    /// gives back when evicted (within a short wait), else none.
    async fn peer_slot_or_evict(&self, ip: IpAddr) -> Option<PeerSlot> {
        if let Some(slot) = self.peer_slot(ip) {
            return Some(slot);
        }
        let victim = self.oldest_unused(|a| a.peer == ip)?;
        victim.evict();
        let until = Instant::now() + Duration::from_millis(500);
        while Instant::now() < until {
            tokio::time::sleep(Duration::from_millis(5)).await;
            if let Some(slot) = self.peer_slot(ip) {
                return Some(slot);
            }
        }
        None
    }

    /// The oldest connection that never made a request and is not being closed, among those
    /// `which` accepts.
    fn oldest_unused(&self, which: impl Fn(&Activity) -> bool) -> Option<Arc<Activity>> {
        let open = kbreg_core::sync::lock(&self.open);
        open.activities
            .iter()
            .filter_map(Weak::upgrade)
            .filter(|a| a.never_used() && !a.evicted.load(Ordering::Acquire) && which(a))
            .min_by_key(|a| a.accepted)
    }

    /// A connection slot: a free one, else one a never-used connection gives back when
    /// evicted (within a short wait), else none.
    async fn slot(&self) -> Option<OwnedSemaphorePermit> {
        if let Ok(slot) = Arc::clone(&self.slots).try_acquire_owned() {
            return Some(slot);
        }
        let victim = self.oldest_unused(|_| true)?;
        tracing::info!(
            "every connection slot is taken: closing the oldest that never made a request"
        );
        victim.evict();
        let wait = Arc::clone(&self.slots).acquire_owned();
        tokio::time::timeout(Duration::from_millis(500), wait)
            .await
            .ok()
            .and_then(Result::ok)
    }

    fn peer_slot(&self, ip: IpAddr) -> Option<PeerSlot> {
        let mut open = kbreg_core::sync::lock(&self.open);
        let n = open.per_peer.entry(ip).or_insert(0);
        if *n >= self.limits.max_per_peer {
            return None;
        }
        *n += 1;
        Some(PeerSlot {
            open: Arc::clone(&self.open),
            ip,
        })
    }

    fn warn(&self, addr: SocketAddr, why: &str) {
        let now = self.started.elapsed().as_secs();
        let last = self.last_warning.swap(now, Ordering::Relaxed);
        if last != now {
            tracing::warn!(
                %addr,
                max = self.limits.max_connections,
                per_peer = self.limits.max_per_peer,
                "connection refused: {why}"
            );
        }
    }
}

/// A peer's share of the connections, given back on drop.
struct PeerSlot {
    open: Arc<Mutex<Open>>,
    ip: IpAddr,
}

impl Drop for PeerSlot {
    fn drop(&mut self) {
        let mut open = kbreg_core::sync::lock(&self.open);
        if let Some(n) = open.per_peer.get_mut(&self.ip) {
            *n -= 1;
            if *n == 0 {
                open.per_peer.remove(&self.ip);
            }
        }
    }
}

/// A connection that holds its slots until it closes, and fails with `TimedOut` once it is
/// due to close (no first request in time, idle, or evicted).
pub struct Guarded<T> {
    io: T,
    limits: ConnectionLimits,
    activity: Arc<Activity>,
    timer: Pin<Box<Sleep>>,
    _slot: OwnedSemaphorePermit,
    _peer: PeerSlot,
}

impl<T> Guarded<T> {
    fn new(
        io: T,
        limits: ConnectionLimits,
        activity: Arc<Activity>,
        slot: OwnedSemaphorePermit,
        peer: PeerSlot,
    ) -> Guarded<T> {
        let first = tokio::time::sleep(limits.first_request);
        Guarded {
            io,
            limits,
            activity,
            timer: Box::pin(first),
            _slot: slot,
            _peer: peer,
        }
    }

    /// The wrapped connection.
    pub fn get_ref(&self) -> &T {
        &self.io
    }

    /// What the connection's requests did.
    pub fn activity(&self) -> &Arc<Activity> {
        &self.activity
    }

    /// `Pending` from the connection: an error instead when the connection is due to close.
    fn pending_or_closed<R>(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<R>> {
        let closed = || {
            Poll::Ready(Err(io::Error::new(
                io::ErrorKind::TimedOut,
                "connection closed: no request in time",
            )))
        };
        if self.activity.evicted.load(Ordering::Acquire) {
            return closed();
        }
        *kbreg_core::sync::lock(&self.activity.waker) = Some(cx.waker().clone());
        loop {
            match self.timer.as_mut().poll(cx) {
                Poll::Pending => return Poll::Pending,
                Poll::Ready(()) => {
                    let next = match self.activity.deadline(&self.limits) {
                        // a request runs: look again an idle period later
                        None => Instant::now() + self.limits.idle_timeout,
                        Some(due) if due > Instant::now() => due,
                        Some(_) => return closed(),
                    };
                    self.timer.as_mut().reset(next.into());
                }
            }
        }
    }
}

impl<T: AsyncRead + Unpin> AsyncRead for Guarded<T> {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        match Pin::new(&mut this.io).poll_read(cx, buf) {
            Poll::Ready(r) => Poll::Ready(r),
            Poll::Pending => this.pending_or_closed(cx),
        }
    }
}

impl<T: AsyncWrite + Unpin> AsyncWrite for Guarded<T> {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        match Pin::new(&mut this.io).poll_write(cx, buf) {
            Poll::Ready(r) => Poll::Ready(r),
            Poll::Pending => this.pending_or_closed(cx),
        }
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().io).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().io).poll_shutdown(cx)
    }
}

impl tonic::transport::server::Connected for Guarded<TcpStream> {
    type ConnectInfo = PeerInfo;

    fn connect_info(&self) -> PeerInfo {
        PeerInfo {
            remote: self.io.peer_addr().ok(),
            activity: Arc::clone(&self.activity),
        }
    }
}

/// When a request reached the server (put in its extensions by [`TrackLayer`]): its client's
/// timeout counts from here, as tonic's own `grpc-timeout` timer does, not from when its
/// handler starts, which on a busy server may be much later.
#[derive(Debug, Clone, Copy)]
pub struct Arrival(pub Instant);

/// The layer that counts each request on its connection's [`Activity`] (found in the
/// request's extensions as a [`PeerInfo`]), from its start until its response's body ends:
/// a stream keeps its connection busy while it runs.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrackLayer;

impl<S> tower::Layer<S> for TrackLayer {
    type Service = Track<S>;

    fn layer(&self, inner: S) -> Track<S> {
        Track(inner)
    }
}

/// See [`TrackLayer`].
#[derive(Debug, Clone)]
pub struct Track<S>(S);

type BoxFuture<T> = Pin<Box<dyn Future<Output = T> + Send>>;

impl<S, B, R> tower::Service<http::Request<B>> for Track<S>
where
    S: tower::Service<http::Request<B>, Response = http::Response<R>>,
    S::Future: Send + 'static,
{
    type Response = http::Response<Tracked<R>>;
    type Error = S::Error;
    type Future = BoxFuture<Result<Self::Response, S::Error>>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), S::Error>> {
        self.0.poll_ready(cx)
    }

    fn call(&mut self, mut request: http::Request<B>) -> Self::Future {
        let guard = request
            .extensions()
            .get::<PeerInfo>()
            .map(|p| p.activity.begin());
        request.extensions_mut().insert(Arrival(Instant::now()));
        let response = self.0.call(request);
        Box::pin(async move {
            let response = response.await?;
            Ok(response.map(|body| Tracked { body, guard }))
        })
    }
}

/// A response body that ends its request (on its connection's [`Activity`]) when it ends or
/// is dropped.
pub struct Tracked<B> {
    body: B,
    guard: Option<InFlight>,
}

impl<B: http_body::Body + Unpin> http_body::Body for Tracked<B> {
    type Data = B::Data;
    type Error = B::Error;

    fn poll_frame(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<http_body::Frame<B::Data>, B::Error>>> {
        let this = self.get_mut();
        let frame = Pin::new(&mut this.body).poll_frame(cx);
        if let Poll::Ready(None) = frame {
            this.guard = None;
        }
        frame
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> http_body::SizeHint {
        self.body.size_hint()
    }
}
