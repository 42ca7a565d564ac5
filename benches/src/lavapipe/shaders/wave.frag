void main()
{
	FragColor = vec4(0.4,0.4,0.8,1.0);
}
