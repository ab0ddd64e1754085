#version 460
// The shadow maps write depth only.
void main() {}
