layout(location = 2) out float intensity;

void tutorial_main()
{
	vec3 ld;
	intensity = dot(gl.lightDir,Normal);
	gl_Position = ftransform_gl();
}
