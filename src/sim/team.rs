//! A persistent team of threads for the step's stages: each thread keeps its share.
//!
//! While a run steps, every other worker of the pool stays in [`with_team`]. A stage
//! cuts its tasks into one contiguous block per member of the team and publishes them;
//! each member runs the tasks of its own block, front to back, and then takes what is
//! left of the others' blocks, so a member that is late (a busy core) is covered. The
//! caller waits until every task is done: that is the barrier between two stages. Since
//! a member keeps the same block stage after stage and step after step, the nodes and
//! elements it works on stay in its core's cache instead of moving between cores, which
//! is what rayon's stealing did on small models. A helper joins whenever its worker
//! gets to it; until then the stages run as rayon tasks. What a task computes does not
//! depend on the thread that runs it, so results stay bit-identical for any thread count.
use std::cell::{Cell, UnsafeCell};
use std::marker::PhantomData;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Bits of a block's word for its next task (low) and its end (high).
const TASK_BITS: u32 = 32;
const TASK_MASK: u64 = (1 << TASK_BITS) - 1;
/// Most members a team takes (the pool's workers beyond are left idle).
const MAX_MEMBERS: usize = 64;
/// Idle rounds of a helper between two looks at rayon's other work and the OS.
const SPINS_PER_YIELD: u32 = 256;

type Job<'a> = dyn Fn(usize) + Sync + 'a;

/// One member's block of the current stage, `end << 32 | next`, on its own cache line.
#[repr(align(64))]
struct Block(AtomicU64);

/// A counter on its own cache line, so that the threads spinning on one do not slow the
/// threads writing another.
#[repr(align(64))]
struct Padded(AtomicUsize);

/// The shared state of one team.
struct Team {
    blocks: Vec<Block>,
    /// Counts the stages published, so that idle helpers watch one word.
    stage: Padded,
    /// Tasks of the current stage finished so far.
    done: Padded,
    /// The current stage's task body; written by the caller only between stages.
    job: UnsafeCell<Option<&'static Job<'static>>>,
    /// A panic of a helper's task, raised again on the caller.
    panic: Mutex<Option<Box<dyn std::any::Any + Send>>>,
    /// Members so far, the caller included (a helper may join at any stage).
    members: AtomicUsize,
    /// Members that take part in the stages; the others sleep, since other processes
    /// keep their cores busy ([`Watch`]).
    active: AtomicUsize,
    closed: AtomicBool,
}

// SAFETY: `job` is written by the caller only while no task of the team can run (every
// task of the previous stage is done, and no block has a task left), and read by a
// thread only after it claimed a task of the stage that published it.
unsafe impl Sync for Team {}

thread_local! {
    /// The team this thread leads, while [`with_team`] runs.
    static CURRENT: Cell<*const Team> = const { Cell::new(std::ptr::null()) };
}

/// Runs `f` on a worker of the current pool while the pool's other workers serve the
/// stages `f` runs through [`for_each_task`].
pub(crate) fn with_team<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let wanted = (rayon::current_num_threads() - 1).min(MAX_MEMBERS - 1);
    let team = Team {
        blocks: (0..=wanted).map(|_| Block(AtomicU64::new(0))).collect(),
        stage: Padded(AtomicUsize::new(0)),
        done: Padded(AtomicUsize::new(0)),
        job: UnsafeCell::new(None),
        panic: Mutex::new(None),
        members: AtomicUsize::new(1),
        active: AtomicUsize::new(wanted + 1),
        closed: AtomicBool::new(false),
    };
    let mut out = None;
    rayon::scope(|s| {
        // a helper joins whenever its worker gets to it (a woken worker can take
        // milliseconds on a busy machine, and a worker busy with another run may never
        // come): the caller does not wait for it, and stages run on whoever is there
        for _ in 0..wanted {
            s.spawn(|_| serve(&team));
        }
        let _guard = Lead::new(&team);
        out = Some(f());
    });
    out.unwrap()
}

/// Makes this thread the team's caller, and closes the team however `f` ends.
struct Lead<'a> {
    team: &'a Team,
    outer: *const Team,
}

impl<'a> Lead<'a> {
    fn new(team: &'a Team) -> Self {
        let outer = CURRENT.with(|c| c.replace(team));
        Lead { team, outer }
    }
}

impl Drop for Lead<'_> {
    fn drop(&mut self) {
        CURRENT.with(|c| c.set(self.outer));
        self.team.closed.store(true, Ordering::Release);
    }
}

impl Team {
    /// Members of the formed team, the caller included.
    fn size(&self) -> usize {
        self.members.load(Ordering::Acquire).min(self.blocks.len())
    }

    /// Members that take part in the next stage.
    fn working(&self) -> usize {
        self.size().min(self.active.load(Ordering::Relaxed)).max(1)
    }

    /// Runs tasks of the current stage, from block `me` first and then from the others,
    /// and then counts them done at once: one write to the shared counter per member and
    /// stage instead of one per task, whose cache line would cross cores every time.
    fn work(&self, me: usize) {
        let n = self.size();
        let mut ran = 0;
        for k in 0..n {
            let block = &self.blocks[(me + k) % n].0;
            while let Some(t) = claim(block) {
                // SAFETY: the stage that published `job` cannot end before this task is
                // counted done, which is after the loop
                let job = unsafe { *self.job.get() }.expect("a stage with tasks has a job");
                if let Err(p) = catch_unwind(AssertUnwindSafe(|| job(t))) {
                    *self.panic.lock().unwrap_or_else(|e| e.into_inner()) = Some(p);
                }
                ran += 1;
            }
        }
        if ran > 0 {
            self.done.0.fetch_add(ran, Ordering::Release);
        }
    }
}

/// Takes the next task of a block, if any is left.
fn claim(block: &AtomicU64) -> Option<usize> {
    let mut w = block.load(Ordering::Acquire);
    loop {
        let (end, next) = (w >> TASK_BITS, w & TASK_MASK);
        if next >= end {
            return None;
        }
        match block.compare_exchange_weak(w, w + 1, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => return Some(next as usize),
            Err(now) => w = now,
        }
    }
}

/// A helper: runs its share of every stage until the team closes.
fn serve(team: &Team) {
    let open = !team.closed.load(Ordering::Acquire);
    let join = |m: usize| (open && m < team.blocks.len()).then_some(m + 1);
    let Ok(me) = team
        .members
        .fetch_update(Ordering::AcqRel, Ordering::Acquire, join)
    else {
        return;
    };
    let (mut seen, mut idle) = (0, 0u32);
    while !team.closed.load(Ordering::Acquire) {
        if me >= team.active.load(Ordering::Relaxed) {
            // its core is wanted elsewhere: sleep rather than spin until it is free again
            std::thread::sleep(std::time::Duration::from_micros(500));
            continue;
        }
        let stage = team.stage.0.load(Ordering::Acquire);
        if stage != seen {
            seen = stage;
            team.work(me);
            idle = 0;
            continue;
        }
        idle += 1;
        if idle.is_multiple_of(SPINS_PER_YIELD) {
            // other parallel work of the caller (frames, studies) may wait in rayon
            if rayon::yield_now() != Some(rayon::Yield::Executed) {
                std::thread::yield_now();
            }
        } else {
            std::hint::spin_loop();
        }
    }
}

/// Runs `job(t)` once for every task `t` in `0..tasks`: on the team this thread leads,
/// or as rayon tasks where it leads none. Returns when every task is done.
pub(crate) fn for_each_task(tasks: usize, job: &Job<'_>) {
    let team = CURRENT.with(|c| c.get());
    // SAFETY: CURRENT points at the team of a running `with_team` on this thread
    let team = unsafe { team.as_ref() };
    if let Some(t) = team {
        WATCH.with(|w| w.borrow_mut().look(t));
    }
    match team {
        Some(t) if tasks > 1 && t.working() > 1 => run_stage(t, tasks, job),
        Some(t) if t.size() > 1 => (0..tasks).for_each(job),
        _ if tasks > 1 && rayon::current_num_threads() > 1 => {
            use rayon::prelude::*;
            (0..tasks).into_par_iter().for_each(job)
        }
        _ => (0..tasks).for_each(job),
    }
}

thread_local! {
    /// The caller's look at the other processes' load, for the team it leads.
    static WATCH: std::cell::RefCell<Watch> = std::cell::RefCell::new(Watch::default());
}

/// Whether teams follow the other processes' load: unless `FDEM_TEAM_WATCH=0`.
fn watching() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("FDEM_TEAM_WATCH").is_none_or(|v| v != "0"))
}

/// Every [`Watch::EVERY`] of the caller's stages and at most every half second, how many
/// cores other processes kept busy since the last look; the team keeps as many members
/// as there are cores free ([`super::cores::members_for`]).
#[derive(Default)]
struct Watch {
    stages: u32,
    last: Option<(std::time::Instant, super::cores::Counters)>,
}

impl Watch {
    const EVERY: u32 = 512;
    const WINDOW: std::time::Duration = std::time::Duration::from_millis(500);

    fn look(&mut self, team: &Team) {
        self.stages = self.stages.wrapping_add(1);
        if !self.stages.is_multiple_of(Self::EVERY) || !watching() {
            return;
        }
        let now = std::time::Instant::now();
        match self.last {
            Some((t, _)) if now - t < Self::WINDOW => {}
            Some((_, before)) => {
                let Some(after) = super::cores::read() else {
                    return;
                };
                let other = super::cores::other_busy(before, after, after.cores);
                let keep = super::cores::members_for(other, after.cores, team.blocks.len());
                team.active.store(keep, Ordering::Relaxed);
                self.last = Some((now, after));
            }
            None => self.last = super::cores::read().map(|c| (now, c)),
        }
    }
}

/// Publishes a stage of `tasks` tasks, runs the caller's share and waits for its end.
fn run_stage(team: &Team, tasks: usize, job: &Job<'_>) {
    // SAFETY: the job lives until this function returns, and every task that reads it
    // is done before then (the wait below); it is cleared before returning
    let job: &'static Job<'static> =
        unsafe { std::mem::transmute::<&Job<'_>, &'static Job<'static>>(job) };
    unsafe { *team.job.get() = Some(job) };
    team.done.0.store(0, Ordering::Relaxed);
    let n = team.working();
    for (k, b) in team.blocks[..n].iter().enumerate() {
        let (start, end) = (k * tasks / n, (k + 1) * tasks / n);
        b.0.store(
            ((end as u64) << TASK_BITS) | start as u64,
            Ordering::Release,
        );
    }
    team.stage.0.fetch_add(1, Ordering::Release);
    team.work(0);
    while team.done.0.load(Ordering::Acquire) < tasks {
        std::hint::spin_loop();
    }
    unsafe { *team.job.get() = None };
    if let Some(p) = team.panic.lock().unwrap_or_else(|e| e.into_inner()).take() {
        resume_unwind(p);
    }
}

/// A mutable slice cut into chunks of `size` that the tasks of one stage take by index.
pub(crate) struct Chunks<'a, T> {
    ptr: *mut T,
    len: usize,
    size: usize,
    _borrow: PhantomData<&'a mut [T]>,
}

// SAFETY: a chunk is handed to one task only (see `Parts`), so sharing the view between
// threads shares nothing mutable twice
unsafe impl<T: Send> Sync for Chunks<'_, T> {}

impl<'a, T> Chunks<'a, T> {
    pub(crate) fn new(slice: &'a mut [T], size: usize) -> Self {
        assert!(size > 0, "chunks of zero size");
        Chunks {
            ptr: slice.as_mut_ptr(),
            len: slice.len(),
            size,
            _borrow: PhantomData,
        }
    }
}

/// A mutable slice cut at given bounds: task `c` takes `bounds[c]..bounds[c + 1]`.
pub(crate) struct Cuts<'a, T> {
    ptr: *mut T,
    bounds: &'a [u32],
    _borrow: PhantomData<&'a mut [T]>,
}

// SAFETY: as for `Chunks`; the bounds never decrease, so the pieces do not overlap
unsafe impl<T: Send> Sync for Cuts<'_, T> {}

impl<'a, T> Cuts<'a, T> {
    /// Panics unless `bounds` run from 0 to the slice's length without decreasing.
    pub(crate) fn new(slice: &'a mut [T], bounds: &'a [u32]) -> Self {
        let whole = bounds.first() == Some(&0) && bounds.last() == Some(&(slice.len() as u32));
        assert!(
            whole && bounds.is_sorted(),
            "cuts that do not cover the slice"
        );
        Cuts {
            ptr: slice.as_mut_ptr(),
            bounds,
            _borrow: PhantomData,
        }
    }
}

/// One slice's share of a stage's tasks.
pub(crate) trait Cut: Sync {
    type Item;
    fn count(&self) -> usize;
    /// Piece `c`. SAFETY: no two live results for the same `c`.
    unsafe fn get(&self, c: usize) -> Self::Item;
}

impl<'a, T: Send> Cut for Chunks<'a, T> {
    type Item = &'a mut [T];
    fn count(&self) -> usize {
        self.len.div_ceil(self.size)
    }
    unsafe fn get(&self, c: usize) -> &'a mut [T] {
        let start = c * self.size;
        let n = self.size.min(self.len - start);
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), n) }
    }
}

impl<'a, T: Send> Cut for Cuts<'a, T> {
    type Item = &'a mut [T];
    fn count(&self) -> usize {
        self.bounds.len() - 1
    }
    unsafe fn get(&self, c: usize) -> &'a mut [T] {
        let (start, end) = (self.bounds[c] as usize, self.bounds[c + 1] as usize);
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), end - start) }
    }
}

/// Chunked slices that a stage walks together, like rayon's zipped `par_chunks_mut`.
pub(crate) trait Parts: Sync {
    type Item;
    /// Chunks common to all the slices (the shortest count).
    fn count(&self) -> usize;
    /// SAFETY: called at most once per index.
    unsafe fn get(&self, c: usize) -> Self::Item;
}

macro_rules! parts_for_tuple {
    ($($t:ident $i:tt),+) => {
        impl<$($t: Cut),+> Parts for ($($t,)+) {
            type Item = ($($t::Item,)+);
            fn count(&self) -> usize {
                [$(self.$i.count()),+].into_iter().min().unwrap_or(0)
            }
            unsafe fn get(&self, c: usize) -> Self::Item {
                unsafe { ($(self.$i.get(c),)+) }
            }
        }
    };
}
parts_for_tuple!(A 0);
parts_for_tuple!(A 0, B 1);
parts_for_tuple!(A 0, B 1, C 2);
parts_for_tuple!(A 0, B 1, C 2, D 3);
parts_for_tuple!(A 0, B 1, C 2, D 3, E 4);
parts_for_tuple!(A 0, B 1, C 2, D 3, E 4, F 5);

/// Runs `f(c, chunks)` for every chunk index `c` of `parts`, each index once, on the
/// team (or rayon) through [`for_each_task`].
pub(crate) fn for_each_chunk<P: Parts>(parts: P, f: impl Fn(usize, P::Item) + Sync) {
    let n = parts.count();
    // SAFETY: for_each_task runs every index in 0..n exactly once
    for_each_task(n, &|c| f(c, unsafe { parts.get(c) }));
}

/// `[f(0), f(1), …, f(n − 1)]`, evaluated in chunks of `size` indices on the team (or
/// rayon) through [`for_each_chunk`]; each value depends only on its index.
pub(crate) fn map_indices<T: Send + Default + Clone>(
    n: usize,
    size: usize,
    f: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let mut out = vec![T::default(); n];
    for_each_chunk((Chunks::new(&mut out, size),), |c, (out,)| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = f(c * size + k);
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_chunk_is_visited_once_on_a_team_and_without_one() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        for on_team in [true, false] {
            let (mut a, mut b) = (vec![0u32; 1000], vec![0u64; 40]);
            let mut body = || {
                for _ in 0..50 {
                    for_each_chunk(
                        (Chunks::new(&mut a, 25), Chunks::new(&mut b, 1)),
                        |c, (a, b)| {
                            a.iter_mut().for_each(|v| *v += 1);
                            b[0] += c as u64;
                        },
                    );
                }
            };
            pool.install(|| if on_team { with_team(body) } else { body() });
            assert!(a.iter().all(|&v| v == 50));
            assert!(b.iter().enumerate().all(|(c, &v)| v == 50 * c as u64));
        }
    }

    /// A team shrunk to its caller (other processes took the cores) and grown again
    /// still runs every task of every stage once, the sleeping helper taking none.
    #[test]
    fn a_shrunk_team_runs_every_task_once() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let mut a = vec![0u32; 4000];
        pool.install(|| {
            with_team(|| {
                for round in 0..300 {
                    let keep = if (100..200).contains(&round) { 1 } else { 2 };
                    CURRENT.with(|c| {
                        // SAFETY: with_team's team is alive while its body runs
                        let team = unsafe { &*c.get() };
                        team.active.store(keep, Ordering::Relaxed);
                    });
                    for_each_chunk((Chunks::new(&mut a, 10),), |_, (piece,)| {
                        piece.iter_mut().for_each(|v| *v += 1)
                    });
                }
            })
        });
        assert!(a.iter().all(|&v| v == 300));
    }

    #[test]
    fn cuts_hand_out_uneven_and_empty_pieces_and_refuse_bad_bounds() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let bounds = [0, 0, 3, 3, 10];
        let mut a = vec![u32::MAX; 10];
        pool.install(|| {
            with_team(|| {
                for_each_chunk((Cuts::new(&mut a, &bounds),), |c, (piece,)| {
                    piece.iter_mut().for_each(|v| *v = c as u32)
                })
            })
        });
        assert_eq!(a, [1, 1, 1, 3, 3, 3, 3, 3, 3, 3]);
        for bad in [&[0, 4, 3, 10][..], &[0, 9], &[1, 10]] {
            let r = catch_unwind(AssertUnwindSafe(|| Cuts::new(&mut a, bad).count()));
            assert!(r.is_err(), "bounds {bad:?} accepted");
        }
    }

    #[test]
    fn a_panicking_task_panics_the_caller_and_the_team_ends() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let r = pool.install(|| {
            catch_unwind(AssertUnwindSafe(|| {
                with_team(|| for_each_task(64, &|t| assert!(t != 40, "task 40")))
            }))
        });
        assert!(r.is_err());
    }
}
