//! A system's checkpoint: the disks, the time offset and the tally, then each effect's
//! own state.

use super::{Particle, System, Tally};
use crate::core::persist::{CheckpointError, Persist, Reader, Writer};
use crate::core::seams::{Baths, Boundary, Flight, PairRule};

impl<P: PairRule<D>, B: Baths<D>, F: Flight<D>, W: Boundary<D>, const D: usize> Persist
    for System<P, B, F, W, D>
{
    fn save(&self, w: &mut Writer) {
        save_disks(w, &self.p, self.time_offset, &self.tally);
        let t = &self.tally;
        self.rule.save(w);
        self.baths.save(w);
        if W::CONTACTS {
            w.tag(b"BNDY");
            w.u64(t.boundary_contacts);
            t.boundary_input.save(w);
            self.boundary.save(w);
        }
        if F::ACTIVE {
            w.tag(b"FELD");
            t.field_work.save(w);
        }
        if W::SHEAR {
            w.tag(b"SHRT");
            w.u64(t.crossings);
            t.shear_kinetic.save(w);
            t.shear_collisional.save(w);
            t.crossing_mass.save(w);
        }
    }

    fn load(&mut self, r: &mut Reader) -> Result<(), CheckpointError> {
        load_disks(r, &mut self.p, &mut self.time_offset, &mut self.tally)?;
        self.rule.load(r)?;
        self.baths.load(r)?;
        if W::CONTACTS {
            r.tag(b"BNDY")?;
            self.tally.boundary_contacts = r.u64()?;
            self.tally.boundary_input.load(r)?;
            self.boundary.load(r)?;
        }
        if F::ACTIVE {
            r.tag(b"FELD")?;
            self.tally.field_work.load(r)?;
        }
        if W::SHEAR {
            r.tag(b"SHRT")?;
            self.tally.crossings = r.u64()?;
            self.tally.shear_kinetic.load(r)?;
            self.tally.shear_collisional.load(r)?;
            self.tally.crossing_mass.load(r)?;
        }
        Ok(())
    }
}

/// Writes the disks (spheres), the time offset and the tally (the part of a system's
/// state that does not depend on its effects: one function per dimension, not one per
/// effect combination).
#[inline(never)]
fn save_disks<const D: usize>(w: &mut Writer, p: &[Particle<D>], time_offset: f64, tally: &Tally) {
    w.tag(b"PART");
    w.u64(p.len() as u64);
    for q in p {
        for &x in q.x.iter().chain(&q.v) {
            w.f64(x);
        }
        w.f64(q.t);
        w.f64(q.radius);
        w.u32(q.count);
        w.u32(q.species);
    }
    w.f64(time_offset);
    w.tag(b"TALY");
    let t = tally;
    w.u64(t.collisions);
    w.u64s(&t.pair_collisions);
    w.u64(t.grazing);
    w.u64(t.line_crossings);
    w.u64(t.resets);
    for s in [
        &t.collision_loss,
        &t.bath_input,
        &t.bath_injected,
        &t.bath_removed,
        &t.gross_flux,
        &t.virial,
    ] {
        s.save(w);
    }
}

/// Reads what [`save_disks`] wrote, checking it against the scene's disks.
#[inline(never)]
fn load_disks<const D: usize>(
    r: &mut Reader,
    p: &mut [Particle<D>],
    time_offset: &mut f64,
    tally: &mut Tally,
) -> Result<(), CheckpointError> {
    r.tag(b"PART")?;
    let n = r.u64()? as usize;
    if n != p.len() {
        return Err(CheckpointError::Mismatch(format!(
            "the checkpoint holds {n} particles, the scene has {}",
            p.len()
        )));
    }
    for (i, q) in p.iter_mut().enumerate() {
        let mut x = [0.0; D];
        for c in &mut x {
            *c = r.f64()?;
        }
        let mut v = [0.0; D];
        for c in &mut v {
            *c = r.f64()?;
        }
        let t = r.f64()?;
        let radius = r.f64()?;
        let count = r.u32()?;
        let species = r.u32()?;
        if radius != q.radius || species != q.species {
            return Err(CheckpointError::Mismatch(format!(
                "particle {i} has radius {radius} and species {species} in the checkpoint, \
                     radius {} and species {} in the scene",
                q.radius, q.species
            )));
        }
        *q = Particle {
            x,
            v,
            t,
            radius,
            count,
            species,
            mass: q.mass,
        };
    }
    *time_offset = r.f64()?;
    r.tag(b"TALY")?;
    let t = tally;
    t.collisions = r.u64()?;
    t.pair_collisions = r.u64s("pair collision counts", Some(t.pair_collisions.len()))?;
    t.grazing = r.u64()?;
    t.line_crossings = r.u64()?;
    t.resets = r.u64()?;
    for s in [
        &mut t.collision_loss,
        &mut t.bath_input,
        &mut t.bath_injected,
        &mut t.bath_removed,
        &mut t.gross_flux,
        &mut t.virial,
    ] {
        s.load(r)?;
    }
    Ok(())
}
