void tutorial_main()
{
	vec4 v = vec4(Vertex);
	v.z = 0.0;
	gl_Position = gl.ModelViewProjectionMatrix * v;
}
