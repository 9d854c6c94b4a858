/**
 * The few materials the scene uses. Every shader program costs a compile the first time it is drawn
 * (tens of milliseconds on a phone, far more on a software renderer), so all meshes share a handful of
 * programs: lit (Phong) instanced with per-instance colour, lit plain, unlit double-sided, and lines.
 * All are "transparent" (an opacity of 1 draws exactly like an opaque material, with depth writes),
 * because three.js compiles opaque and transparent materials into different programs.
 */
import * as THREE from 'three';

/*
 * Materials are cached and never disposed: disposing the last material that uses a program makes
 * three.js delete the program, and the next chain would compile it again. There are only a few
 * dozen (a few colours per theme), so keeping them costs nothing.
 */
const cache = new Map<string, THREE.Material>();

function cached<T extends THREE.Material>(key: string, make: () => T): T {
  let m = cache.get(key) as T | undefined;
  if (!m) { m = make(); cache.set(key, m); }
  return m;
}

/** A lit material for meshes; opacity below 1 blends and stops writing depth. Shared: do not dispose. */
export function lit(color: number, opacity = 1, shininess = 40): THREE.MeshPhongMaterial {
  return cached(`lit ${color} ${opacity} ${shininess}`, () => new THREE.MeshPhongMaterial({ color, shininess, transparent: true, opacity, depthWrite: opacity >= 1 }));
}

/**
 * An unlit, double-sided material (arcs, rings, halos). Shared: do not dispose. Drawn in one pass:
 * three.js otherwise draws a transparent double-sided material twice (back faces, then front),
 * flagging it for a new program lookup before each pass, every frame; these shapes are flat, so
 * one pass draws them the same.
 */
export function flat(color: number, opacity = 1): THREE.MeshBasicMaterial {
  return cached(`flat ${color} ${opacity}`, () => new THREE.MeshBasicMaterial({ color, transparent: true, opacity, side: THREE.DoubleSide, depthWrite: opacity >= 1, forceSinglePass: true }));
}

/** A line material. Shared: do not dispose. */
export function line(color: number, opacity = 1): THREE.LineBasicMaterial {
  return cached(`line ${color} ${opacity}`, () => new THREE.LineBasicMaterial({ color, transparent: true, opacity }));
}

/** Gives an InstancedMesh a per-instance colour attribute (white), so it shares the instanced program. */
export function withInstanceColor<T extends THREE.InstancedMesh>(mesh: T): T {
  const white = new THREE.Color(1, 1, 1);
  for (let i = 0; i < mesh.instanceMatrix.count; i++) mesh.setColorAt(i, white);
  return mesh;
}
