// The real SH basis to band 2 (Ramamoorthi & Hanrahan 2001's order, k = l^2 + l + m), shared by
// sh_project.comp and sh_cells.comp: c[k] += L Y_k(d) for a unit direction d, and the clamped
// cosine's band factors (A0 = pi, A1 = 2 pi / 3, A2 = pi / 4).
void addSH9(inout vec3 c[9], vec3 L, vec3 d) {
  c[0] += L * 0.282095;
  c[1] += L * 0.488603 * d.y;
  c[2] += L * 0.488603 * d.z;
  c[3] += L * 0.488603 * d.x;
  c[4] += L * 1.092548 * d.x * d.y;
  c[5] += L * 1.092548 * d.y * d.z;
  c[6] += L * 0.315392 * (3.0 * d.z * d.z - 1.0);
  c[7] += L * 1.092548 * d.x * d.z;
  c[8] += L * 0.546274 * (d.x * d.x - d.y * d.y);
}
float cosineBand(uint k) { return k == 0u ? float(PRISM_PI) : k < 4u ? float(2.0 * PRISM_PI / 3.0) : float(PRISM_PI / 4.0); }
uint bandOf(uint k) { return k == 0u ? 0u : k < 4u ? 1u : 2u; }
